# libFuzzer harnesses, one per reader (scripts/fuzz.sh builds them with clang in build-fuzz
# and runs each for a bounded time; docs/robustness.md). Only with SCM_FUZZ (clang).
foreach(reader scene mesh dem)
  add_executable(fuzz_${reader} fuzz_${reader}.cpp)
  target_link_libraries(fuzz_${reader} PRIVATE scm_io)
  target_include_directories(fuzz_${reader} PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_options(fuzz_${reader} PRIVATE -fsanitize=fuzzer)
endforeach()
