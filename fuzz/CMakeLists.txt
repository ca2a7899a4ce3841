# libFuzzer targets (ANCFDAE_FUZZ, clang): the model-file reader, validator and builder, and the
# element executable's option parsing. scripts/fuzz.sh builds them and runs each for a bounded
# time on the seed corpus in fuzz/corpus/ with the dictionaries in fuzz/dict/.
function(ancfdae_fuzzer name source)
  add_executable(${name} ${source})
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  target_link_libraries(${name} PRIVATE ${ARGN} ancfdae_warnings)
endfunction()

ancfdae_fuzzer(fuzz_model_file model_file_fuzzer.cpp ancfdae::engine)
ancfdae_fuzzer(fuzz_element_cli element_cli_fuzzer.cpp ancfdae_element_cli)
