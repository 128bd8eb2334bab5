#include "touchline/math/state_io.h"

#include <fmt/format.h>

namespace touchline {

void StateWriter::Section(std::string_view name) { String(name); }

void StateWriter::String(std::string_view s) {
  Size(s.size());
  Raw(s.data(), s.size());
}

void StateWriter::Mat(const cv::Mat& m) {
  const int32_t header[3] = {m.rows, m.cols, m.type()};
  Raw(header, sizeof(header));
  if (m.empty()) return;
  const cv::Mat c = m.isContinuous() ? m : m.clone();
  Size(c.total() * c.elemSize());
  Raw(c.data, c.total() * c.elemSize());
}

void StateReader::Fail(std::string_view what) {
  if (error_) return;
  error_ = fmt::format(
      "{}: state section '{}' unreadable at byte {} ({}); the checkpoint was "
      "written by another layout or is damaged",
      source_, section_, pos_, what);
}

Status StateReader::status() const {
  if (error_) return ParseError(*error_);
  return OkStatus();
}

bool StateReader::ReadSize(uint64_t* n) {
  if (!ok() || Remaining() < sizeof(*n)) {
    Fail("truncated");
    return false;
  }
  std::memcpy(n, bytes_.data() + pos_, sizeof(*n));
  pos_ += sizeof(*n);
  return true;
}

bool StateReader::ExpectSize(uint64_t size, std::string_view what) {
  uint64_t n = 0;
  if (!ReadSize(&n)) return false;
  if (n != size) {
    Fail(fmt::format("{} of {} bytes where {} were expected", what, n, size));
    return false;
  }
  return true;
}

void StateReader::Raw(void* p, size_t n) {
  if (!ok()) return;
  if (Remaining() < n) return Fail("truncated");
  std::memcpy(p, bytes_.data() + pos_, n);
  pos_ += n;
}

void StateReader::Section(std::string_view name) {
  std::string got;
  String(&got);
  if (ok() && got != name) Fail(fmt::format("section '{}' where '{}' was expected", got, name));
  if (ok()) section_ = name;
}

void StateReader::String(std::string* s) {
  s->clear();
  uint64_t n = 0;
  if (!ReadSize(&n)) return;
  if (n > Remaining()) return Fail("string size");
  s->assign(bytes_.data() + pos_, n);
  pos_ += n;
}

void StateReader::Mat(cv::Mat* m) {
  int32_t header[3] = {0, 0, 0};
  Raw(header, sizeof(header));
  m->release();
  if (!ok()) return;
  if (header[0] == 0 || header[1] == 0) return;
  if (header[0] < 0 || header[1] < 0) return Fail("image size");
  cv::Mat out;
  try {
    out.create(header[0], header[1], header[2]);
  } catch (const cv::Exception&) {
    return Fail("image type");
  }
  if (!ExpectSize(out.total() * out.elemSize(), "image")) return;
  Raw(out.data, out.total() * out.elemSize());
  if (ok()) *m = out;
}

void StateReader::End() {
  if (ok() && Remaining() != 0) Fail(fmt::format("{} bytes left over", Remaining()));
}

}  // namespace touchline
