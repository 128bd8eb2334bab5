#!/usr/bin/env python3
"""Rewrites a YOLOX ONNX export into an equivalent graph OpenCV 4.6 runs faster.

Two exact rewrites (the outputs agree up to float rounding):

1. The Focus stem as one convolution. YOLOX's stem (yolox.py, Focus) moves each 2x2 pixel block into channels with
four strided slices and a concat, then runs a 3x3 convolution (stride 1, pad
1) on the half-resolution 12-channel tensor. That is exactly a 6x6
convolution with stride 2 and pad 2 on the full-resolution 3-channel image
(the rewrite YOLOv5 6.0 made): output (i, j) reads half-resolution rows
i-1..i+1, which are full-resolution rows 2i-2..2i+3. OpenCV 4.6 DNN runs the
strided slices slowly (25 of 133 ms of the soccer detector's forward pass at
960x544 on one thread), and the 6x6 convolution costs less than the 3x3
one on 12 channels did (15 against 20 ms).
2. SPP as a cascade (YOLOv5's SPPF): max pools of 5, 9 and 13 on one
   tensor are the 5x5 pool applied once, twice and three times (a clipped
   window's maximum of clipped windows' maxima is the larger clipped
   window's maximum), so the 9x9 and 13x13 pools become 5x5 ones.

usage: rewrite_onnx.py IN.onnx OUT.onnx [--check IMAGE_OR_VIDEO]
--check runs both files through cv2.dnn on one real frame (letterboxed to
the export's input size) and prints the largest output difference.
"""
import argparse
import sys

import numpy as np
import onnx
from onnx import helper, numpy_helper

# The concat order of yolox.py's Focus: top-left, bottom-left, top-right,
# bottom-right, as (row offset, column offset) in the 2x2 block.
FOCUS_ORDER = [(0, 0), (1, 0), (0, 1), (1, 1)]


def focus_weight_to_strided(w):
    """(out, 12, 3, 3) Focus conv weight -> (out, 3, 6, 6) stride-2 weight."""
    out_c, in_c, kh, kw = w.shape
    assert in_c % 4 == 0 and kh == 3 and kw == 3, w.shape
    colours = in_c // 4
    w6 = np.zeros((out_c, colours, 6, 6), dtype=w.dtype)
    for p, (py, px) in enumerate(FOCUS_ORDER):
        for di in range(3):
            for dj in range(3):
                w6[:, :, 2 * di + py, 2 * dj + px] = w[:, p * colours:(p + 1) * colours, di, dj]
    return w6


def strided_weight_to_focus(w6):
    """The inverse: (out, 3, 6, 6) stride-2 weight -> (out, 12, 3, 3)."""
    out_c, colours, kh, kw = w6.shape
    assert kh == 6 and kw == 6, w6.shape
    w = np.zeros((out_c, 4 * colours, 3, 3), dtype=w6.dtype)
    for p, (py, px) in enumerate(FOCUS_ORDER):
        for di in range(3):
            for dj in range(3):
                w[:, p * colours:(p + 1) * colours, di, dj] = w6[:, :, 2 * di + py, 2 * dj + px]
    return w


def fuse(model):
    g = model.graph
    by_output = {o: n for n in g.node for o in n.output}
    consumers = {}
    for n in g.node:
        for i in n.input:
            consumers.setdefault(i, []).append(n)
    image = g.input[0].name
    # The stem conv: a Conv whose input is a Concat of four Slice chains
    # that start at the graph input.
    for conv in g.node:
        if conv.op_type != "Conv":
            continue
        concat = by_output.get(conv.input[0])
        if concat is None or concat.op_type != "Concat" or len(concat.input) != 4:
            continue
        removed = [concat]
        ok = True
        for i in concat.input:
            n = by_output.get(i)
            chain = []
            while n is not None and n.op_type == "Slice":
                chain.append(n)
                if n.input[0] == image:
                    break
                n = by_output.get(n.input[0])
            if not chain or chain[-1].input[0] != image:
                ok = False
                break
            removed += chain
        if not ok:
            continue
        attrs = {a.name: helper.get_attribute_value(a) for a in conv.attribute}
        if list(attrs.get("kernel_shape", [])) != [3, 3] or list(attrs.get("strides", [1, 1])) != [1, 1] \
                or list(attrs.get("pads", [0] * 4)) != [1, 1, 1, 1] or attrs.get("group", 1) != 1:
            continue
        inits = {t.name: t for t in g.initializer}
        w = numpy_helper.to_array(inits[conv.input[1]])
        w6 = focus_weight_to_strided(w)
        new_w = numpy_helper.from_array(w6, conv.input[1] + ".stride2")
        g.initializer.append(new_w)
        g.initializer.remove(inits[conv.input[1]])
        inputs = [image, new_w.name] + list(conv.input[2:])
        fused = helper.make_node("Conv", inputs, list(conv.output), name=conv.name + "_fused_focus",
                                 kernel_shape=[6, 6], strides=[2, 2], pads=[2, 2, 2, 2],
                                 dilations=[1, 1], group=1)
        # Slices' now unused Constant inputs go too.
        gone = {id(n) for n in removed} | {id(conv)}
        constants = set()
        for n in removed:
            constants.update(n.input[1:])
        keep = []
        for n in g.node:
            if id(n) in gone:
                if n is conv:
                    keep.append(fused)
                continue
            if n.op_type == "Constant" and n.output[0] in constants and all(
                    id(c) in gone for c in consumers.get(n.output[0], [])):
                continue
            keep.append(n)
        del g.node[:]
        g.node.extend(keep)
        return True
    return False


def cascade_spp(model):
    """Max pools k, k + (k-1), k + 2(k-1), ... of one tensor (stride 1, same
    padding) -> a chain of k x k pools. Returns how many pools changed."""
    g = model.graph
    pools = {}
    for n in g.node:
        if n.op_type != "MaxPool":
            continue
        a = {x.name: helper.get_attribute_value(x) for x in n.attribute}
        k = list(a.get("kernel_shape", []))
        if len(k) != 2 or k[0] != k[1] or list(a.get("strides", [1, 1])) != [1, 1] \
                or list(a.get("pads", [])) != [k[0] // 2] * 4 or a.get("ceil_mode", 0) != 0 \
                or len(n.output) != 1:
            continue
        pools.setdefault(n.input[0], []).append((k[0], n))
    changed = 0
    for source, group in pools.items():
        group.sort(key=lambda t: t[0])
        k0 = group[0][0]
        if len(group) < 2 or any(k != k0 + i * (k0 - 1) for i, (k, _) in enumerate(group)):
            continue
        previous = group[0][1].output[0]
        for k, n in group[1:]:
            n.input[0] = previous
            del n.attribute[:]
            n.attribute.extend([helper.make_attribute("kernel_shape", [k0, k0]),
                                helper.make_attribute("strides", [1, 1]),
                                helper.make_attribute("pads", [k0 // 2] * 4),
                                helper.make_attribute("ceil_mode", 0)])
            previous = n.output[0]
            changed += 1
    # A pool now reads the previous one's output: keep the nodes in
    # topological order (the pools were siblings, in kernel order).
    return changed


def check(original, fused, source):
    import cv2
    cap = cv2.VideoCapture(source)
    ok, frame = cap.read()
    if not ok:
        frame = cv2.imread(source)
    if frame is None:
        sys.exit(f"rewrite_onnx: cannot read a frame from {source}")
    shape = [d.dim_value for d in onnx.load(original).graph.input[0].type.tensor_type.shape.dim]
    h, w = shape[2], shape[3]
    s = min(w / frame.shape[1], h / frame.shape[0])
    img = cv2.resize(frame, (round(frame.shape[1] * s), round(frame.shape[0] * s)))
    pad = np.full((h, w, 3), 114, np.uint8)
    pad[:img.shape[0], :img.shape[1]] = img
    blob = cv2.dnn.blobFromImage(pad)
    outs = []
    for path in (original, fused):
        net = cv2.dnn.readNet(path)
        net.setInput(blob)
        outs.append(net.forward())
    diff = np.abs(outs[0] - outs[1])
    print(f"max |original - fused| {diff.max():.3g} over {outs[0].size} outputs "
          f"(objectness column max {diff[..., 4].max():.3g})")
    return diff.max()


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("input")
    ap.add_argument("output")
    ap.add_argument("--check", help="an image or video whose first frame both files are run on")
    a = ap.parse_args()
    model = onnx.load(a.input)
    if not fuse(model):
        sys.exit("rewrite_onnx: no Focus stem (four strided Slice chains, Concat, 3x3 Conv) found")
    pools = cascade_spp(model)
    onnx.checker.check_model(model)
    onnx.save(model, a.output)
    print(f"wrote {a.output}: {len(model.graph.node)} nodes, Focus stem fused, {pools} SPP pools cascaded")
    if a.check:
        check(a.input, a.output, a.check)


if __name__ == "__main__":
    main()
