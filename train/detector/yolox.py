"""YOLOX-nano (Ge et al. 2021, "YOLOX: Exceeding YOLO Series in 2021") in PyTorch.

The architecture follows the paper's nano configuration (depth 0.33, width
0.25, depthwise convolutions): CSPDarknet backbone with a Focus stem and SPP,
PAFPN neck, decoupled head over strides 8/16/32. Batch norm is folded into
each convolution (conv with bias + SiLU), as in the exported ONNX files, so
the weights load one to one from an ONNX file's initializers
(load_onnx_weights). The output is the raw head layout of YOLOX exports:
1 x N x (5 + classes), [x, y, w, h] offsets (decode: xy = (xy + grid) *
stride, wh = exp(wh) * stride), objectness and class scores after sigmoid.
"""

import torch
import torch.nn as nn


class Conv(nn.Module):
    """Convolution (batch norm folded in) + SiLU."""

    def __init__(self, cin, cout, k, stride=1, groups=1):
        super().__init__()
        self.conv = nn.Conv2d(cin, cout, k, stride, (k - 1) // 2, groups=groups, bias=True)
        self.act = nn.SiLU()

    def forward(self, x):
        return self.act(self.conv(x))


class DWConv(nn.Module):
    """Depthwise k x k then pointwise 1 x 1."""

    def __init__(self, cin, cout, k, stride=1):
        super().__init__()
        self.dconv = Conv(cin, cin, k, stride, groups=cin)
        self.pconv = Conv(cin, cout, 1)

    def forward(self, x):
        return self.pconv(self.dconv(x))


class Bottleneck(nn.Module):
    def __init__(self, cin, cout, shortcut):
        super().__init__()
        self.conv1 = Conv(cin, cout, 1)
        self.conv2 = DWConv(cout, cout, 3)
        self.add = shortcut and cin == cout

    def forward(self, x):
        y = self.conv2(self.conv1(x))
        return y + x if self.add else y


class CSPLayer(nn.Module):
    def __init__(self, cin, cout, n, shortcut=True):
        super().__init__()
        hidden = cout // 2
        self.conv1 = Conv(cin, hidden, 1)
        self.conv2 = Conv(cin, hidden, 1)
        self.conv3 = Conv(2 * hidden, cout, 1)
        self.m = nn.Sequential(*[Bottleneck(hidden, hidden, shortcut) for _ in range(n)])

    def forward(self, x):
        x1 = self.conv1(x)
        x2 = self.conv2(x)
        x1 = self.m(x1)
        return self.conv3(torch.cat([x1, x2], 1))


class SPP(nn.Module):
    def __init__(self, cin, cout, ks=(5, 9, 13)):
        super().__init__()
        hidden = cin // 2
        self.conv1 = Conv(cin, hidden, 1)
        self.m = nn.ModuleList([nn.MaxPool2d(k, 1, k // 2) for k in ks])
        self.conv2 = Conv(hidden * (len(ks) + 1), cout, 1)

    def forward(self, x):
        x = self.conv1(x)
        return self.conv2(torch.cat([x] + [m(x) for m in self.m], 1))


class Focus(nn.Module):
    """Space-to-depth: 2x2 pixel blocks into channels, then a 3x3 conv."""

    def __init__(self, cin, cout):
        super().__init__()
        self.conv = Conv(cin * 4, cout, 3)

    def forward(self, x):
        tl = x[..., ::2, ::2]
        tr = x[..., ::2, 1::2]
        bl = x[..., 1::2, ::2]
        br = x[..., 1::2, 1::2]
        return self.conv(torch.cat([tl, bl, tr, br], 1))


class Backbone(nn.Module):
    def __init__(self, base=16, depth=1):
        super().__init__()
        self.stem = Focus(3, base)
        self.dark2 = nn.Sequential(DWConv(base, base * 2, 3, 2), CSPLayer(base * 2, base * 2, depth))
        self.dark3 = nn.Sequential(DWConv(base * 2, base * 4, 3, 2), CSPLayer(base * 4, base * 4, depth * 3))
        self.dark4 = nn.Sequential(DWConv(base * 4, base * 8, 3, 2), CSPLayer(base * 8, base * 8, depth * 3))
        self.dark5 = nn.Sequential(DWConv(base * 8, base * 16, 3, 2), SPP(base * 16, base * 16),
                                   CSPLayer(base * 16, base * 16, depth, shortcut=False))

    def forward(self, x):
        x = self.dark2(self.stem(x))
        c3 = self.dark3(x)
        c4 = self.dark4(c3)
        c5 = self.dark5(c4)
        return c3, c4, c5


class PAFPN(nn.Module):
    def __init__(self, ch=(64, 128, 256), depth=1):
        super().__init__()
        self.backbone = Backbone()
        c3, c4, c5 = ch
        self.up = nn.Upsample(scale_factor=2, mode="nearest")
        self.lateral_conv0 = Conv(c5, c4, 1)
        self.C3_p4 = CSPLayer(2 * c4, c4, depth, False)
        self.reduce_conv1 = Conv(c4, c3, 1)
        self.C3_p3 = CSPLayer(2 * c3, c3, depth, False)
        self.bu_conv2 = DWConv(c3, c3, 3, 2)
        self.C3_n3 = CSPLayer(2 * c3, c4, depth, False)
        self.bu_conv1 = DWConv(c4, c4, 3, 2)
        self.C3_n4 = CSPLayer(2 * c4, c5, depth, False)

    def forward(self, x):
        x2, x1, x0 = self.backbone(x)
        fpn_out0 = self.lateral_conv0(x0)
        f = self.C3_p4(torch.cat([self.up(fpn_out0), x1], 1))
        fpn_out1 = self.reduce_conv1(f)
        pan_out2 = self.C3_p3(torch.cat([self.up(fpn_out1), x2], 1))
        pan_out1 = self.C3_n3(torch.cat([self.bu_conv2(pan_out2), fpn_out1], 1))
        pan_out0 = self.C3_n4(torch.cat([self.bu_conv1(pan_out1), fpn_out0], 1))
        return pan_out2, pan_out1, pan_out0


class Head(nn.Module):
    def __init__(self, num_classes, ch=(64, 128, 256), width=64):
        super().__init__()
        self.num_classes = num_classes
        self.stems = nn.ModuleList([Conv(c, width, 1) for c in ch])
        self.cls_convs = nn.ModuleList(
            [nn.Sequential(DWConv(width, width, 3), DWConv(width, width, 3)) for _ in ch])
        self.reg_convs = nn.ModuleList(
            [nn.Sequential(DWConv(width, width, 3), DWConv(width, width, 3)) for _ in ch])
        self.cls_preds = nn.ModuleList([nn.Conv2d(width, num_classes, 1) for _ in ch])
        self.reg_preds = nn.ModuleList([nn.Conv2d(width, 4, 1) for _ in ch])
        self.obj_preds = nn.ModuleList([nn.Conv2d(width, 1, 1) for _ in ch])

    def forward(self, feats, raw=False):
        """raw=False: the export layout (sigmoided obj/cls), 1 x N x (5+C).
        raw=True: logits, for the loss."""
        outs = []
        for k, x in enumerate(feats):
            x = self.stems[k](x)
            cls = self.cls_preds[k](self.cls_convs[k](x))
            reg_feat = self.reg_convs[k](x)
            reg = self.reg_preds[k](reg_feat)
            obj = self.obj_preds[k](reg_feat)
            if not raw:
                obj, cls = obj.sigmoid(), cls.sigmoid()
            outs.append(torch.cat([reg, obj, cls], 1).flatten(2))
        return torch.cat(outs, 2).permute(0, 2, 1)


ACTIVATIONS = {"silu": nn.SiLU, "relu": nn.ReLU, "hardswish": nn.Hardswish, "leaky": lambda: nn.LeakyReLU(0.1)}


class YOLOX(nn.Module):
    """act: "silu" (the paper's, and the COCO file's) or "relu" (cheaper on
    OpenCV 4.6's CPU path: fused into the convolution, where SiLU is a
    separate layer evaluated one expf at a time)."""

    def __init__(self, num_classes=80, act="silu"):
        super().__init__()
        self.backbone = PAFPN()
        self.head = Head(num_classes)
        self.act = act
        if act != "silu":
            for m in self.modules():
                if isinstance(m, Conv):
                    m.act = ACTIVATIONS[act]()

    def forward(self, x, raw=False):
        return self.head(self.backbone(x), raw)


def load_onnx_weights(model, onnx_path, skip_classes=False, trailing_ok=False):
    """Copies the ONNX file's convolution weights into `model`, in graph order.

    The exported graph lists its Conv nodes in the order the original model
    ran them; this model runs its convolutions in the same order, so the k-th
    Conv node's (weight, bias) initializers are the k-th conv's. Every shape
    is checked. skip_classes: leave cls_preds as they are (a different class
    count); their COCO weights are returned for initialising new classes.
    trailing_ok: the file may hold more Conv nodes after the model's own (a
    ball head, ball_head.py, runs after the detector); they are not read.
    """
    import onnx
    from onnx import numpy_helper

    graph = onnx.load(onnx_path).graph
    init = {i.name: numpy_helper.to_array(i) for i in graph.initializer}
    onnx_convs = [(n.input[1], n.input[2]) for n in graph.node if n.op_type == "Conv"]

    order = []
    hooks = [m.register_forward_hook(lambda mod, i, o: order.append(mod))
             for m in model.modules() if isinstance(m, nn.Conv2d)]
    with torch.no_grad():
        model(torch.zeros(1, 3, 64, 64))
    for h in hooks:
        h.remove()
    if trailing_ok and len(onnx_convs) > len(order):
        onnx_convs = onnx_convs[:len(order)]
    if len(order) != len(onnx_convs):
        raise ValueError(f"{onnx_path}: {len(onnx_convs)} Conv nodes, the model has {len(order)}")
    names = {m: n for n, m in model.named_modules()}
    coco_cls = []
    for conv, (wname, bname) in zip(order, onnx_convs):
        w_np = init[wname]
        if w_np.ndim == 4 and w_np.shape[2:] == (6, 6) and tuple(conv.weight.shape[2:]) == (3, 3) \
                and w_np.shape[1] * 4 == conv.weight.shape[1]:
            # A stem rewritten by rewrite_onnx.py (one 6x6 stride-2 conv):
            # back to the Focus conv's weight.
            from rewrite_onnx import strided_weight_to_focus
            w_np = strided_weight_to_focus(w_np)
        w, b = torch.from_numpy(w_np.copy()), torch.from_numpy(init[bname].copy())
        if ".cls_preds." in "." + names[conv] + "." and (skip_classes or w.shape != conv.weight.shape):
            coco_cls.append((w, b))
            continue
        if w.shape != conv.weight.shape or b.shape != conv.bias.shape:
            raise ValueError(f"{names[conv]}: ONNX {wname} has shape {tuple(w.shape)}, "
                             f"model {tuple(conv.weight.shape)}")
        with torch.no_grad():
            conv.weight.copy_(w)
            conv.bias.copy_(b)
    return coco_cls
