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
find_library(MECAB_LIBRARY mecab REQUIRED)
find_path(MECAB_INCLUDE_DIR mecab.h REQUIRED)
# Lip capture: ffmpeg's libraries decode the video and its audio; dlib finds the face and fits the landmarks.
pkg_check_modules(FFMPEG REQUIRED IMPORTED_TARGET libavformat libavcodec libswscale libswresample libavutil)
find_package(dlib REQUIRED)
# Preview video: cairo draws the frames (the ffmpeg program encodes them).
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)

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
file(GLOB VOCALIP_DATA_FILES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/data/*/*.tsv ${CMAKE_SOURCE_DIR}/data/model/*.vocalip)
vocalip_embed(${CMAKE_BINARY_DIR}/generated/embedded_data.cpp ${VOCALIP_DATA_FILES})

# One folder per stage; every .cpp under src/ except the CLI is library code.
file(GLOB_RECURSE VOCALIP_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/src/*.cpp)
list(FILTER VOCALIP_SOURCES EXCLUDE REGEX "/src/cli/")
add_library(vocalip_lib STATIC ${VOCALIP_SOURCES} ${CMAKE_BINARY_DIR}/generated/embedded_data.cpp)
set_target_properties(vocalip_lib PROPERTIES OUTPUT_NAME vocalip POSITION_INDEPENDENT_CODE ON)
target_include_directories(vocalip_lib PUBLIC ${CMAKE_SOURCE_DIR}/src PRIVATE ${MECAB_INCLUDE_DIR} ${POCKETSPHINX_INCLUDE_DIRS})
target_compile_options(vocalip_lib PRIVATE -Wall -Wextra)
# The senone scorer rounds every step of a Gaussian density as PocketSphinx does: no fused multiply-add.
set_source_files_properties(${CMAKE_SOURCE_DIR}/src/align/senone_scorer.cpp PROPERTIES COMPILE_OPTIONS -ffp-contract=off)
target_compile_definitions(vocalip_lib PRIVATE
  VOCALIP_POCKETSPHINX_MODEL_DIR="${VOCALIP_POCKETSPHINX_MODEL_DIR}"
  VOCALIP_MECAB_DIC_DIR="${VOCALIP_MECAB_DIC_DIR}"
  VOCALIP_ESPEAK_DATA_DIR="${VOCALIP_ESPEAK_DATA_DIR}")
target_link_libraries(vocalip_lib PUBLIC
  PkgConfig::SNDFILE PkgConfig::SAMPLERATE ${POCKETSPHINX_LINK_LIBRARIES} PkgConfig::ESPEAK
  nlohmann_json::nlohmann_json ${MECAB_LIBRARY} PkgConfig::CAIRO PkgConfig::LIBLO)
target_link_libraries(vocalip_lib PRIVATE PkgConfig::FFMPEG dlib::dlib)

file(GLOB VOCALIP_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/src/cli/*.cpp)
add_executable(vocalip ${VOCALIP_CLI_SOURCES})
target_link_libraries(vocalip PRIVATE vocalip_lib CLI11::CLI11)
target_compile_options(vocalip PRIVATE -Wall -Wextra)
install(TARGETS vocalip vocalip_lib)

# The web viewer of `vocalip view` (web/: three.js, three-vrm): Vite builds it into build/web, installed as
# share/vocalip/web beside bin/vocalip. It needs web/node_modules (npm ci in web/, done by scripts/setup.sh).
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)
target_link_libraries(vocalip PRIVATE PkgConfig::HTTPLIB)
set(VOCALIP_VIEWER_BUILD_DIR ${CMAKE_BINARY_DIR}/web)
target_compile_definitions(vocalip PRIVATE VOCALIP_VIEWER_BUILD_DIR="${VOCALIP_VIEWER_BUILD_DIR}")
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
