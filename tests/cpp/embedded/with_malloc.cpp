// A firmware that links malloc and free, which make embedded's no-heap check must refuse (mk/embedded.mk,
// no-allocator-selfcheck): a check that passes it finds nothing.
#include <cstdlib>

int main() {
  void* volatile p = std::malloc(16);
  std::free(p);
  return 0;
}
