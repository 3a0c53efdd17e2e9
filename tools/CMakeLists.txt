# Programs that make the project's derived data (run through scripts/): not installed, not tests.
add_executable(train_default_model train_default_model.cpp)
target_link_libraries(train_default_model PRIVATE vocalip_lib)
target_compile_options(train_default_model PRIVATE -Wall -Wextra)
