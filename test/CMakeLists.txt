# Unit tests (GoogleTest, label "unit") and end-to-end tests (shell, label "e2e"), all in ctest.
add_subdirectory(unit)
add_subdirectory(e2e)
add_subdirectory(tiny-target)
if(KFGI_FUZZ)
  add_subdirectory(fuzz)
endif()
