add_test(NAME lint.clang_format COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/lint.sh)
