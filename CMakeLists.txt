cmake_minimum_required(VERSION 3.25)
project(vocalip VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

find_package(PkgConfig REQUIRED)
pkg_check_modules(SNDFILE REQUIRED IMPORTED_TARGET sndfile)
pkg_check_modules(SAMPLERATE REQUIRED IMPORTED_TARGET samplerate)
pkg_check_modules(POCKETSPHINX REQUIRED pocketsphinx)
# Debian's pocketsphinx.pc names /usr/include/sphinxbase, which does not exist: keep only real paths.
list(FILTER POCKETSPHINX_INCLUDE_DIRS EXCLUDE REGEX "^/usr/include/sphinxbase$")
pkg_check_modules(ESPEAK REQUIRED IMPORTED_TARGET espeak-ng)
# VMC protocol output of vocalip stream (OSC over UDP).
pkg_check_modules(LIBLO REQUIRED IMPORTED_TARGET liblo)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_library(MECAB_LIBRARY mecab REQUIRED)
find_path(MECAB_INCLUDE_DIR mecab.h REQUIRED)
# Lip capture: ffmpeg's libraries decode the video and its audio; dlib finds the face and fits the landmarks.
pkg_check_modules(FFMPEG REQUIRED IMPORTED_TARGET libavformat libavcodec libswscale libswresample libavutil)
find_package(dlib REQUIRED)
# Preview video: cairo draws the frames (the ffmpeg program encodes them).
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)
# vocalip view serves the web viewer with cpp-httplib.
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)

# Sanitizer build of everything (library, CLI, tests): scripts/sanitize.sh runs the test suite with it.
option(VOCALIP_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
if(VOCALIP_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

# Where the acoustic model and dictionaries live on Debian; overridable at run time (see README).
set(VOCALIP_POCKETSPHINX_MODEL_DIR "/usr/share/pocketsphinx/model/en-us" CACHE PATH "pocketsphinx-en-us model")
set(VOCALIP_MECAB_DIC_DIR "/var/lib/mecab/dic/open-jtalk/naist-jdic" CACHE PATH "Open JTalk MeCab dictionary")
set(VOCALIP_ESPEAK_DATA_DIR "" CACHE PATH "espeak-ng data (empty: library default)")

# Phone tables and other data files are embedded into the library, so the installed tool needs no data dir.
include(cmake/embed.cmake)
file(GLOB VOCALIP_DATA_FILES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/data/*/*.tsv
     ${CMAKE_SOURCE_DIR}/data/model/*.vocalip)
vocalip_embed(${CMAKE_BINARY_DIR}/generated/embedded_data.cpp ${VOCALIP_DATA_FILES})

# One folder per stage. vocalip_lib is every stage but capture/ (ffmpeg's libraries, dlib) and render/ (cairo),
# which are libraries of their own, so that a run loads only the shared libraries it uses (see the plugins below).
add_library(vocalip_headers INTERFACE)
target_include_directories(vocalip_headers INTERFACE ${CMAKE_SOURCE_DIR}/src)
target_link_libraries(vocalip_headers INTERFACE nlohmann_json::nlohmann_json)

file(GLOB_RECURSE VOCALIP_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/src/*.cpp)
list(FILTER VOCALIP_SOURCES EXCLUDE REGEX "/src/(cli|capture|render|api)/")
add_library(vocalip_lib STATIC ${VOCALIP_SOURCES} ${CMAKE_BINARY_DIR}/generated/embedded_data.cpp)
set_target_properties(vocalip_lib PROPERTIES OUTPUT_NAME vocalip POSITION_INDEPENDENT_CODE ON)
target_include_directories(vocalip_lib PRIVATE ${MECAB_INCLUDE_DIR} ${POCKETSPHINX_INCLUDE_DIRS} ${ESPEAK_INCLUDE_DIRS})
# Position-independent (for vocalip_cli.so) but not interposable: a function may be inlined into its callers in its
# own file, as in an executable (vocalip_cli.so binds its calls to itself anyway, -Bsymbolic-functions below).
target_compile_options(vocalip_lib PRIVATE -Wall -Wextra -fno-semantic-interposition)
# The senone scorer rounds every step of a Gaussian density as PocketSphinx does: no fused multiply-add.
set_source_files_properties(${CMAKE_SOURCE_DIR}/src/align/senone_scorer.cpp PROPERTIES COMPILE_OPTIONS -ffp-contract=off)
# espeak-ng, liblo and MeCab are opened with dlopen on first use (src/core/espeak.cpp, src/stream/vmc_sender.cpp,
# src/text/japanese.cpp), not linked: espeak-ng's audio output pulls in some 25 shared libraries that a run whose
# words are all in the dictionary never needs, only `stream --vmc` sends OSC and only Japanese needs MeCab; their
# headers are enough here.
include(cmake/soname.cmake)
list(GET ESPEAK_LINK_LIBRARIES 0 VOCALIP_ESPEAK_LIBRARY)
vocalip_soname(VOCALIP_ESPEAK_SONAME ${VOCALIP_ESPEAK_LIBRARY})
find_library(VOCALIP_LIBLO_LIBRARY lo HINTS ${LIBLO_LIBRARY_DIRS} REQUIRED)
vocalip_soname(VOCALIP_LIBLO_SONAME ${VOCALIP_LIBLO_LIBRARY})
vocalip_soname(VOCALIP_MECAB_SONAME ${MECAB_LIBRARY})
target_include_directories(vocalip_lib PRIVATE ${LIBLO_INCLUDE_DIRS})
target_compile_definitions(vocalip_lib PRIVATE
  VOCALIP_POCKETSPHINX_MODEL_DIR="${VOCALIP_POCKETSPHINX_MODEL_DIR}"
  VOCALIP_MECAB_DIC_DIR="${VOCALIP_MECAB_DIC_DIR}"
  VOCALIP_ESPEAK_DATA_DIR="${VOCALIP_ESPEAK_DATA_DIR}")
set_source_files_properties(${CMAKE_SOURCE_DIR}/src/core/espeak.cpp PROPERTIES
  COMPILE_DEFINITIONS VOCALIP_ESPEAK_SONAME="${VOCALIP_ESPEAK_SONAME}")
set_source_files_properties(${CMAKE_SOURCE_DIR}/src/stream/vmc_sender.cpp PROPERTIES
  COMPILE_DEFINITIONS VOCALIP_LIBLO_SONAME="${VOCALIP_LIBLO_SONAME}")
set_source_files_properties(${CMAKE_SOURCE_DIR}/src/text/japanese.cpp PROPERTIES
  COMPILE_DEFINITIONS VOCALIP_MECAB_SONAME="${VOCALIP_MECAB_SONAME}")
target_link_libraries(vocalip_lib PUBLIC
  vocalip_headers PkgConfig::SNDFILE PkgConfig::SAMPLERATE ${POCKETSPHINX_LINK_LIBRARIES} ${CMAKE_DL_LIBS})
target_link_libraries(vocalip_lib PRIVATE Eigen3::Eigen)  # header-only: training's solves

# capture/ and render/: each an object library, linked into a static library (with vocalip_lib, for tests,
# benches and fuzzers) and into the CLI's plugin of its command.
file(GLOB VOCALIP_CAPTURE_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/src/capture/*.cpp)
file(GLOB VOCALIP_RENDER_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/src/render/*.cpp)
set(VOCALIP_CAPTURE_LIBRARIES PkgConfig::FFMPEG dlib::dlib)
set(VOCALIP_RENDER_LIBRARIES PkgConfig::CAIRO)
foreach(stage capture render)
  string(TOUPPER ${stage} STAGE)
  add_library(vocalip_${stage}_objects OBJECT ${VOCALIP_${STAGE}_SOURCES})
  set_target_properties(vocalip_${stage}_objects PROPERTIES POSITION_INDEPENDENT_CODE ON)
  target_compile_options(vocalip_${stage}_objects PRIVATE -Wall -Wextra)
  target_link_libraries(vocalip_${stage}_objects PRIVATE vocalip_headers ${VOCALIP_${STAGE}_LIBRARIES})
  add_library(vocalip_${stage} STATIC $<TARGET_OBJECTS:vocalip_${stage}_objects>)
  target_link_libraries(vocalip_${stage} PUBLIC vocalip_lib ${VOCALIP_${STAGE}_LIBRARIES})
endforeach()

# The CLI. The vocalip binary is a launcher (src/cli/launcher/) that links libc alone: it opens vocalip_cli.so,
# every command and all of vocalip_lib, with dlopen (so `vocalip --version` loads none of its libraries). capture,
# render and view run in plugins, vocalip_<command>.so, that vocalip_cli.so opens with dlopen only for their
# command (src/cli/plugin_commands.h): the other commands never load ffmpeg's libraries, dlib, cairo or
# cpp-httplib. A plugin holds only its command and stage; everything else it calls is in vocalip_cli.so, which
# therefore has all of vocalip_lib and exports its symbols (binding its own calls to them at link time,
# -Bsymbolic-functions, so that loading it looks up only the symbols of other libraries).
file(GLOB VOCALIP_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/src/cli/*.cpp)
set(VOCALIP_PLUGIN_INSTALL_DIR lib/vocalip)
add_library(vocalip_cli MODULE ${VOCALIP_CLI_SOURCES})
set_target_properties(vocalip_cli PROPERTIES PREFIX "")
target_link_libraries(vocalip_cli PRIVATE "$<LINK_LIBRARY:WHOLE_ARCHIVE,vocalip_lib>" CLI11::CLI11)
target_link_options(vocalip_cli PRIVATE -Wl,--as-needed -Wl,-Bsymbolic-functions)
target_compile_options(vocalip_cli PRIVATE -Wall -Wextra)
target_compile_definitions(vocalip_cli PRIVATE VOCALIP_PLUGIN_INSTALL_DIR="${VOCALIP_PLUGIN_INSTALL_DIR}"
                                               VOCALIP_VERSION="${PROJECT_VERSION}")
add_executable(vocalip ${CMAKE_SOURCE_DIR}/src/cli/launcher/main.cpp)
target_include_directories(vocalip PRIVATE ${CMAKE_SOURCE_DIR}/src)
target_link_libraries(vocalip PRIVATE ${CMAKE_DL_LIBS})
target_link_options(vocalip PRIVATE -Wl,--as-needed)
target_compile_options(vocalip PRIVATE -Wall -Wextra -fno-exceptions)
target_compile_definitions(vocalip PRIVATE VOCALIP_PLUGIN_INSTALL_DIR="${VOCALIP_PLUGIN_INSTALL_DIR}"
                                           VOCALIP_VERSION="${PROJECT_VERSION}")
add_dependencies(vocalip vocalip_cli)
set(VOCALIP_VIEWER_BUILD_DIR ${CMAKE_BINARY_DIR}/web)
foreach(command capture render view)
  add_library(vocalip_${command}_plugin MODULE ${CMAKE_SOURCE_DIR}/src/cli/plugins/${command}.cpp)
  set_target_properties(vocalip_${command}_plugin PROPERTIES OUTPUT_NAME vocalip_${command} PREFIX "")
  target_compile_options(vocalip_${command}_plugin PRIVATE -Wall -Wextra)
  target_link_options(vocalip_${command}_plugin PRIVATE -Wl,--as-needed)
  target_link_libraries(vocalip_${command}_plugin PRIVATE vocalip_headers CLI11::CLI11)
  add_dependencies(vocalip_cli vocalip_${command}_plugin)
endforeach()
target_sources(vocalip_capture_plugin PRIVATE $<TARGET_OBJECTS:vocalip_capture_objects>)
target_link_libraries(vocalip_capture_plugin PRIVATE ${VOCALIP_CAPTURE_LIBRARIES})
target_sources(vocalip_render_plugin PRIVATE $<TARGET_OBJECTS:vocalip_render_objects>)
target_link_libraries(vocalip_render_plugin PRIVATE ${VOCALIP_RENDER_LIBRARIES})
target_link_libraries(vocalip_view_plugin PRIVATE PkgConfig::HTTPLIB)
target_compile_definitions(vocalip_view_plugin PRIVATE VOCALIP_VIEWER_BUILD_DIR="${VOCALIP_VIEWER_BUILD_DIR}")
# The C library for programs of other languages and engines (src/api/vocalip.h): libvocalip.so with the C API alone
# exported (cmake/vocalip.map), the header and a pkg-config file. The static stage libraries are the build's own
# (tests, benches, the CLI) and are not installed.
include(GNUInstallDirs)
add_library(vocalip_shared SHARED ${CMAKE_SOURCE_DIR}/src/api/vocalip.cpp)
set_target_properties(vocalip_shared PROPERTIES OUTPUT_NAME vocalip VERSION ${PROJECT_VERSION} SOVERSION 0
                                                C_VISIBILITY_PRESET hidden CXX_VISIBILITY_PRESET hidden
                                                LINK_DEPENDS ${CMAKE_SOURCE_DIR}/cmake/vocalip.map)
target_include_directories(vocalip_shared INTERFACE ${CMAKE_SOURCE_DIR}/src/api)
target_link_libraries(vocalip_shared PRIVATE vocalip_lib)
target_link_options(vocalip_shared PRIVATE -Wl,--version-script=${CMAKE_SOURCE_DIR}/cmake/vocalip.map -Wl,--no-undefined
                                           -Wl,--as-needed)
target_compile_options(vocalip_shared PRIVATE -Wall -Wextra)
target_compile_definitions(vocalip_shared PRIVATE VOCALIP_VERSION="${PROJECT_VERSION}")
file(RELATIVE_PATH VOCALIP_PC_INCLUDEDIR /p/${CMAKE_INSTALL_LIBDIR}/pkgconfig /p/${CMAKE_INSTALL_INCLUDEDIR})
configure_file(${CMAKE_SOURCE_DIR}/cmake/vocalip.pc.in ${CMAKE_BINARY_DIR}/vocalip.pc @ONLY)
install(TARGETS vocalip vocalip_shared)
install(FILES ${CMAKE_SOURCE_DIR}/src/api/vocalip.h DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(FILES ${CMAKE_BINARY_DIR}/vocalip.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
install(FILES ${CMAKE_SOURCE_DIR}/integrations/python/vocalip.py DESTINATION ${CMAKE_INSTALL_DATADIR}/vocalip/python)
install(TARGETS vocalip_cli vocalip_capture_plugin vocalip_render_plugin vocalip_view_plugin
        LIBRARY DESTINATION ${VOCALIP_PLUGIN_INSTALL_DIR})

# The web viewer of `vocalip view` (web/: three.js, three-vrm): Vite builds it into build/web, installed as
# share/vocalip/web beside bin/vocalip. It needs web/node_modules (npm ci in web/, done by scripts/setup.sh).
find_program(NPM npm)
if(NPM AND EXISTS ${CMAKE_SOURCE_DIR}/web/node_modules/vite)
  file(GLOB_RECURSE VOCALIP_WEB_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/web/src/*)
  add_custom_command(OUTPUT ${VOCALIP_VIEWER_BUILD_DIR}/index.html
    COMMAND ${NPM} run --silent build -- --outDir ${VOCALIP_VIEWER_BUILD_DIR} --emptyOutDir --logLevel warn
    WORKING_DIRECTORY ${CMAKE_SOURCE_DIR}/web
    DEPENDS ${VOCALIP_WEB_SOURCES} ${CMAKE_SOURCE_DIR}/web/index.html ${CMAKE_SOURCE_DIR}/web/vite.config.js
            ${CMAKE_SOURCE_DIR}/web/package-lock.json
    COMMENT "Building the web viewer with Vite")
  add_custom_target(viewer ALL DEPENDS ${VOCALIP_VIEWER_BUILD_DIR}/index.html)
else()
  message(WARNING "web/node_modules is missing, so vocalip view has no viewer: run npm ci in web/ and re-run cmake")
endif()
install(DIRECTORY ${VOCALIP_VIEWER_BUILD_DIR}/ DESTINATION share/vocalip/web OPTIONAL)

enable_testing()
add_subdirectory(tests)
add_subdirectory(bench)
add_subdirectory(tools)
add_subdirectory(integrations/blender)
option(VOCALIP_FUZZ "Build libFuzzer targets (clang)" OFF)
if(VOCALIP_FUZZ)
  add_subdirectory(fuzz)
endif()

# Bundled examples, made by the project itself: espeak-ng (English) and Open JTalk (Japanese) speak the
# example texts at build time. No recorded speech is shipped.
find_program(ESPEAK_NG espeak-ng REQUIRED)
add_custom_command(OUTPUT ${CMAKE_BINARY_DIR}/examples/hello.wav
  COMMAND ${CMAKE_COMMAND} -E make_directory ${CMAKE_BINARY_DIR}/examples
  COMMAND ${ESPEAK_NG} -v en-us -s 150 -f ${CMAKE_SOURCE_DIR}/examples/hello.txt -w ${CMAKE_BINARY_DIR}/examples/hello.wav
  DEPENDS ${CMAKE_SOURCE_DIR}/examples/hello.txt
  COMMENT "Synthesising the bundled English example with espeak-ng")
# The test avatar: a VRM 1.0 head with the five vowel expressions (tools/make_vrm_head.cpp).
add_custom_command(OUTPUT ${CMAKE_BINARY_DIR}/examples/vocalip-head.vrm
  COMMAND ${CMAKE_COMMAND} -E make_directory ${CMAKE_BINARY_DIR}/examples
  COMMAND make_vrm_head ${CMAKE_BINARY_DIR}/examples/vocalip-head.vrm
  DEPENDS make_vrm_head
  COMMENT "Making the VRM test head")
add_custom_target(examples ALL DEPENDS ${CMAKE_BINARY_DIR}/examples/hello.wav ${CMAKE_BINARY_DIR}/examples/vocalip-head.vrm)
