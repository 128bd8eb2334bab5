// Binary state of the stateful parts of the pipeline, for `analyze`'s
// checkpoints (doc/formats.md, "checkpoint"). A writer appends named
// sections of plain values; a reader reads them back in the same order and
// checks each section's name and each value's size, so a checkpoint of
// another layout is refused instead of misread. Values are copied bit for
// bit (doubles included), so a restored state continues exactly as the
// saved one would have. The layout is that of the build that wrote it: a
// checkpoint is read back by the same touchline build only (the caller
// checks that).
#pragma once

#include <cstdint>
#include <cstring>
#include <map>
#include <opencv2/core.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <type_traits>
#include <unordered_map>
#include <vector>

#include "touchline/util/status.h"

namespace touchline {

class StateWriter {
 public:
  // Starts a named section (checked by StateReader::Section).
  void Section(std::string_view name);
  template <class T>
  requires std::is_trivially_copyable_v<T>
  void Pod(const T& value) {
    Size(sizeof(T));
    Raw(&value, sizeof(T));
  }
  template <class T>
  requires std::is_trivially_copyable_v<T>
  void PodVector(const std::vector<T>& values) {
    Size(sizeof(T));
    Size(values.size());
    if (!values.empty()) Raw(values.data(), sizeof(T) * values.size());
  }
  // Maps in their iteration order (an unordered_map: sorted by key, so the
  // bytes do not depend on the hash table's history).
  template <class K, class V>
  requires std::is_trivially_copyable_v<K> && std::is_trivially_copyable_v<V>
  void PodMap(const std::map<K, V>& map) {
    Size(map.size());
    for (const auto& [k, v] : map) {
      Pod(k);
      Pod(v);
    }
  }
  template <class K, class V>
  requires std::is_trivially_copyable_v<K> && std::is_trivially_copyable_v<V>
  void PodMap(const std::unordered_map<K, V>& map) {
    PodMap(std::map<K, V>(map.begin(), map.end()));
  }
  void String(std::string_view s);
  void Mat(const cv::Mat& m);  // Any type and size, empty included.

  const std::string& bytes() const { return bytes_; }

 private:
  void Size(uint64_t n) { Raw(&n, sizeof(n)); }
  void Raw(const void* p, size_t n) { bytes_.append(static_cast<const char*>(p), n); }
  std::string bytes_;
};

// Reads what StateWriter wrote. The first mismatch (a section name, a
// value's size, the end of the data) is kept and every later read does
// nothing; status() names it and the section it was in.
class StateReader {
 public:
  StateReader(std::string_view bytes, std::string source)
      : bytes_(bytes), source_(std::move(source)) {}
  void Section(std::string_view name);
  template <class T>
  requires std::is_trivially_copyable_v<T>
  void Pod(T* value) {
    if (!ExpectSize(sizeof(T), "value")) return;
    Raw(value, sizeof(T));
  }
  template <class T>
  requires std::is_trivially_copyable_v<T>
  void PodVector(std::vector<T>* values) {
    values->clear();
    if (!ExpectSize(sizeof(T), "element")) return;
    uint64_t n = 0;
    if (!ReadSize(&n) || n > Remaining() / std::max<size_t>(1, sizeof(T)))
      return Fail("vector size");
    values->resize(n);
    if (n > 0) Raw(values->data(), sizeof(T) * n);
  }
  template <class M>
  void PodMap(M* map) {
    map->clear();
    uint64_t n = 0;
    if (!ReadSize(&n) || n > Remaining()) return Fail("map size");
    for (uint64_t i = 0; i < n && ok(); ++i) {
      typename M::key_type k{};
      typename M::mapped_type v{};
      Pod(&k);
      Pod(&v);
      map->emplace(k, v);
    }
  }
  void String(std::string* s);
  void Mat(cv::Mat* m);
  // Fails unless every byte was read.
  void End();

  bool ok() const { return !error_; }
  Status status() const;

 private:
  void Fail(std::string_view what);
  bool ReadSize(uint64_t* n);
  bool ExpectSize(uint64_t size, std::string_view what);
  void Raw(void* p, size_t n);
  size_t Remaining() const { return bytes_.size() - pos_; }

  std::string_view bytes_;
  std::string source_;
  size_t pos_ = 0;
  std::string section_;
  std::optional<std::string> error_;
};

}  // namespace touchline
