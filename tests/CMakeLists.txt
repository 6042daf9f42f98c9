# The test suite mirrors the source tree; one GoogleTest executable per component.

sortie_add_test(f16_test
  SOURCES
    shared/aircraft/f16/f16_textbook_test.cc
    shared/aircraft/f16/f16_trim_test.cc
  LIBS sortie_core)
