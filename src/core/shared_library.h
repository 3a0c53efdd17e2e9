#pragma once
// A shared library opened on first use instead of linked (dlopen), so that a run maps only the libraries it uses,
// with its functions looked up by name. Never closed: the libraries opened so (espeak-ng, MeCab, liblo) keep
// global state until the process exits.
#include <dlfcn.h>

namespace vocalip {

class SharedLibrary {
 public:
  explicit SharedLibrary(const char* soname) : handle_(dlopen(soname, RTLD_NOW | RTLD_LOCAL)) {}
  // Sets `function` to the library's `name`; false (and null) if the library is not open or lacks it.
  template <typename Function>
  bool bind(Function& function, const char* name) const {
    function = handle_ ? reinterpret_cast<Function>(dlsym(handle_, name)) : nullptr;
    return function != nullptr;
  }

 private:
  void* handle_;
};

}  // namespace vocalip
