// A stable least-significant-digit radix sort, for the large sorts of the pipeline.
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "parallel.hpp"

namespace connect2d::detail {

// Sorts `items` by key(item), an unsigned integer below 2^key_bits, keeping the order of items with
// equal keys; `buffer` is scratch of the same size. digit_bits per pass (2^digit_bits places to
// write to: small enough to stay in the cache), a pass skipped where every key has the same digit;
// each pass in `parts` slices on as many threads, every slice writing its part of each bucket after
// the parts of the slices before it.
template <typename T, typename Key>
void radix_sort(std::vector<T>& items, std::vector<T>& buffer, int key_bits, int digit_bits, std::size_t parts,
                Key key) {
  const std::size_t n = items.size();
  if (n == 0) return;
  const std::size_t buckets = std::size_t{1} << digit_bits;
  buffer.resize(n);
  std::vector<std::size_t> count(parts * buckets);
  for (int shift = 0; shift < key_bits; shift += digit_bits) {
    // By value: the counts written below could otherwise alias the shift and the mask.
    auto digit = [key, shift, mask = buckets - 1](const T& item) {
      return static_cast<std::size_t>(key(item) >> shift) & mask;
    };
    std::fill(count.begin(), count.end(), 0);
    parallel_slices(parts, parts, [&](std::size_t from, std::size_t to) {
      for (std::size_t p = from; p < to; ++p) {
        for (std::size_t i = n * p / parts; i < n * (p + 1) / parts; ++i) ++count[p * buckets + digit(items[i])];
      }
    });
    std::size_t with_first = 0;  // items with the first item's digit
    for (std::size_t p = 0; p < parts; ++p) with_first += count[p * buckets + digit(items[0])];
    if (with_first == n) continue;
    std::size_t sum = 0;
    for (std::size_t b = 0; b < buckets; ++b) {
      for (std::size_t p = 0; p < parts; ++p) {
        const std::size_t here = count[p * buckets + b];
        count[p * buckets + b] = sum;
        sum += here;
      }
    }
    parallel_slices(parts, parts, [&](std::size_t from, std::size_t to) {
      for (std::size_t p = from; p < to; ++p) {
        std::size_t* place = &count[p * buckets];
        for (std::size_t i = n * p / parts; i < n * (p + 1) / parts; ++i) buffer[place[digit(items[i])]++] = items[i];
      }
    });
    items.swap(buffer);
  }
}

}  // namespace connect2d::detail
