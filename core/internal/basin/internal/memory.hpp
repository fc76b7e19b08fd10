#pragma once
// Memory for the large per-element arrays of the libraries (positions, CSR adjacency, heights, quadrics):
// vectors whose pages are advised for transparent huge pages before anything touches them. Private to the
// libraries: not installed, not part of the API.
#include <algorithm>
#include <cstddef>
#include <vector>

namespace basin {

/// Asks the kernel for transparent huge pages on a fresh allocation of at least 1 MB: for every aligned 2 MB
/// page it overlaps (a no-op below 1 MB or where THP is off).
void advise_huge_pages(const void* data, size_t bytes);

/// A capacity of at least `bytes` with which a malloc of that many bytes maps whole 2 MB pages (unchanged
/// below 1 MB). glibc places such a mapping on a 2 MB boundary, so all of the array can get huge pages rather
/// than only its interior: a head or tail of 4 KB pages costs up to 512 faults at each end.
size_t large_capacity_bytes(size_t bytes);

/// Empties v and reserves room for n elements in memory advised for huge pages (see large_capacity_bytes),
/// before anything touches it.
template <class T>
void reserve_large(std::vector<T>& v, size_t n) {
  v.clear();
  v.reserve(std::max(n, large_capacity_bytes(n * sizeof(T)) / sizeof(T)));
  advise_huge_pages(v.data(), v.capacity() * sizeof(T));
}

/// v = n copies of `value`, advising huge pages before the memory is first touched: the large per-element
/// arrays of the segmentation would otherwise spend more time in page faults than in arithmetic. The default
/// `value` of OpenMesh's Vec3 is uninitialised: pass Vec3(0, 0, 0) where zeros are relied on.
template <class T>
void assign_large(std::vector<T>& v, size_t n, const T& value = T()) {
  reserve_large(v, n);
  v.assign(n, value);
}

/// v = n default-constructed elements in memory advised for huge pages, for the caller to fill. For a type
/// whose default constructor leaves it uninitialised (OpenMesh's Vec3) nothing is written here, so the pages
/// are first touched, and cleared by the kernel, in the caller's fill, which may run on every core.
template <class T>
void resize_large(std::vector<T>& v, size_t n) {
  reserve_large(v, n);
  v.resize(n);
}

/// v = a copy of `from`, in memory advised for huge pages (see assign_large).
template <class T>
void copy_large(std::vector<T>& v, const std::vector<T>& from) {
  reserve_large(v, from.size());
  v.assign(from.begin(), from.end());
}

}  // namespace basin
