#pragma once
// Streaming xxHash (XXH3, 64-bit) for canonical state: every variable-length field is
// length-prefixed so that different states cannot produce the same byte stream.

#include <cstdint>
#include <span>
#include <string_view>

namespace sm::model {

class ContentHasher {
 public:
  ContentHasher();
  ~ContentHasher();
  ContentHasher(const ContentHasher&) = delete;
  ContentHasher& operator=(const ContentHasher&) = delete;

  void bytes(const void* data, std::size_t size);
  void u64(std::uint64_t v) { bytes(&v, sizeof v); }
  void i64(std::int64_t v) { bytes(&v, sizeof v); }
  void str(std::string_view s) {
    u64(s.size());
    bytes(s.data(), s.size());
  }
  template <typename T>
  void array(std::span<const T> values) {
    u64(values.size());
    bytes(values.data(), values.size_bytes());
  }
  template <typename Container>
  void array(const Container& c) {
    array(std::span<const typename Container::value_type>(c));
  }
  std::uint64_t digest() const;

 private:
  void* state_;
};

}  // namespace sm::model
