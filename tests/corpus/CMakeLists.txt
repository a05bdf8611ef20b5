# The corpus test: public rulebase files from other projects (SOURCES.md), each loaded and
# evaluated against reference outputs made by the tool that owns its format.
fuzzynav_add_test(corpus
  SOURCES test_corpus.cpp corpus.cpp
  LIBS fuzzynav::dsl fuzzynav::fuzzy_engine PkgConfig::FUZZYLITE)

# Makes the FLL and FCL reference outputs with fuzzylite (not run by ctest):
#   build/bin/corpus_references tests/corpus
add_executable(corpus_references make_references.cpp corpus.cpp)
target_link_libraries(corpus_references PRIVATE fuzzynav::dsl fuzzynav::fuzzy_engine PkgConfig::FUZZYLITE)
fuzzynav_test_flags(corpus_references)
