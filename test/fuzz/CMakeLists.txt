# libFuzzer harnesses (-DLQ_FUZZ=ON, clang): one per reader and one for the
# whole pipeline; scripts/fuzz builds and runs them on the corpus/ seeds.
foreach(format STL OBJ OFF PLY MSH)
  string(TOLOWER ${format} name)
  add_executable(fuzz_${name} fuzz_reader.cpp)
  target_compile_definitions(fuzz_${name} PRIVATE LQ_FUZZ_FORMAT=${format})
  target_link_libraries(fuzz_${name} PRIVATE lq_io)
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
endforeach()
add_executable(fuzz_pipeline fuzz_pipeline.cpp)
target_link_libraries(fuzz_pipeline PRIVATE lq_pipeline)
target_link_options(fuzz_pipeline PRIVATE -fsanitize=fuzzer)
