touchline_add_module(NAME batch MODULES util pipeline EXTERNAL Threads::Threads)
if(TARGET touchline_batch_test)
  # The end-to-end tests run the `touchline` binary.
  add_dependencies(touchline_batch_test touchline)
  # batch_slurm_test.cc is left out of the sanitizer build (see its header).
  if(TOUCHLINE_SANITIZE)
    target_compile_definitions(touchline_batch_test PRIVATE TOUCHLINE_SANITIZE_BUILD=1)
  else()
    target_compile_definitions(touchline_batch_test PRIVATE TOUCHLINE_SANITIZE_BUILD=0)
  endif()
endif()
