# libFuzzer targets (the fuzz preset: clang, ASan + UBSan); scripts/fuzz runs each for a bounded
# time from its seed corpus in tests/fuzz/corpus/NAME.
foreach(target program_text program_binary experiment model store api)
  add_executable(fuzz_${target} ${target}_fuzz.cc)
  target_include_directories(fuzz_${target} PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
endforeach()
target_link_libraries(fuzz_program_text PRIVATE sigel_vm)
target_link_libraries(fuzz_program_binary PRIVATE sigel_vm)
target_link_libraries(fuzz_experiment PRIVATE sigel_config)
target_link_libraries(fuzz_model PRIVATE sigel_sim)
target_link_libraries(fuzz_store PRIVATE sigel_store)
target_link_libraries(fuzz_api PRIVATE sigel_server sigel_experiment)
