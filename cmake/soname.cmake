# vocalip_soname(VAR LIBRARY): the soname of a shared library file, for dlopen: the real file's name up to its
# major version (/usr/lib/.../libespeak-ng.so -> libespeak-ng.so.1.1.51 -> libespeak-ng.so.1).
function(vocalip_soname var library)
  file(REAL_PATH ${library} real)
  get_filename_component(name ${real} NAME)
  string(REGEX MATCH "^.*\\.so\\.[0-9]+" soname ${name})
  if(NOT soname)
    message(FATAL_ERROR "cannot tell the soname of ${real} (expected lib....so.N...)")
  endif()
  set(${var} ${soname} PARENT_SCOPE)
endfunction()
