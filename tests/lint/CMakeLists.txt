# Static checks of the sources (label lint): the root .clang-format over
# firmware/, hal/, sim_hal/ and tests/, the root .clang-tidy over the
# firmware/ and hal/ translation units of this tree's compile_commands.json.
# Both drive the scripts a developer runs by hand (toolchain/format.sh,
# toolchain/tidy.sh). A missing tool fails the test with the package to
# install (toolchain/setup.sh provides both); it is never skipped.
add_test(NAME lint.clang_format
  COMMAND bash ${PROJECT_SOURCE_DIR}/toolchain/format.sh --check)
set_tests_properties(lint.clang_format PROPERTIES LABELS lint TIMEOUT 120)

# Two clang-tidy processes at a time: the test takes both of ctest's slots.
add_test(NAME lint.clang_tidy
  COMMAND bash ${PROJECT_SOURCE_DIR}/toolchain/tidy.sh ${PROJECT_BINARY_DIR})
set_tests_properties(lint.clang_tidy PROPERTIES LABELS lint PROCESSORS 2 TIMEOUT 900)
