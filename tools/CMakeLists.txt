# Programs that make the project's derived data (run through scripts/): not installed, not tests.
add_executable(train_default_model train_default_model.cpp)
target_link_libraries(train_default_model PRIVATE vocalip_lib)
target_compile_options(train_default_model PRIVATE -Wall -Wextra)

# The project's own VRM 1.0 test head (build/examples/vocalip-head.vrm, made by the examples target).
add_executable(make_vrm_head make_vrm_head.cpp)
target_link_libraries(make_vrm_head PRIVATE vocalip_lib)
target_compile_options(make_vrm_head PRIVATE -Wall -Wextra)

add_executable(train_phone_confusion train_phone_confusion.cpp)
target_link_libraries(train_phone_confusion PRIVATE vocalip_lib)
target_compile_options(train_phone_confusion PRIVATE -Wall -Wextra)

add_executable(train_lip_regression train_lip_regression.cpp)
target_link_libraries(train_lip_regression PRIVATE vocalip_lib)
target_compile_options(train_lip_regression PRIVATE -Wall -Wextra)

add_executable(train_ja_phone_classes train_ja_phone_classes.cpp)
target_link_libraries(train_ja_phone_classes PRIVATE vocalip_lib)
target_compile_options(train_ja_phone_classes PRIVATE -Wall -Wextra)
