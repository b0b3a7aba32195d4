# libFuzzer harnesses (tools/fuzz/README.md): only with -DSTYLECOST_FUZZ=ON and clang, as
# tools/fuzz/fuzz.sh configures build-fuzz/. Every library is then built with
# -fsanitize=fuzzer-no-link,address (coverage and AddressSanitizer), the harnesses with
# -fsanitize=fuzzer,address.
set(_fuzz_targets task=1 experiment=2 trajectory=3 cost=4 mjcf=5 label_log=6 http=7 sweep=8 study=9)
add_custom_target(fuzz_all)
foreach(_t ${_fuzz_targets})
  string(REPLACE "=" ";" _kv ${_t})
  list(GET _kv 0 _name)
  list(GET _kv 1 _id)
  add_executable(fuzz_${_name} fuzz_target.cc)
  target_compile_definitions(fuzz_${_name} PRIVATE STYLECOST_FUZZ_TARGET=${_id}
    STYLECOST_ASSETS_DIR="${STYLECOST_ASSETS_DIR}")
  target_link_libraries(fuzz_${_name} PRIVATE stylecost_commands stylecost_sim)
  target_link_options(fuzz_${_name} PRIVATE -fsanitize=fuzzer,address)
  add_dependencies(fuzz_all fuzz_${_name})
endforeach()
