# -DTRACTOR_COOP_SANITIZE=ON: AddressSanitizer + UndefinedBehaviorSanitizer (gcc or clang) for the
# core and every package that finds it through catkin (this file is the core's CFG_EXTRAS), so the
# core, CAN and link libraries and their gtests are built instrumented. Any UB report aborts the
# test. scripts/test --sanitize builds this variant in its own build and devel space.
option(TRACTOR_COOP_SANITIZE "build with -fsanitize=address,undefined" OFF)
if(TRACTOR_COOP_SANITIZE AND NOT TRACTOR_COOP_SANITIZE_APPLIED_${PROJECT_NAME})
  set(TRACTOR_COOP_SANITIZE_APPLIED_${PROJECT_NAME} TRUE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer -g)
  foreach(kind EXE SHARED MODULE)
    string(APPEND CMAKE_${kind}_LINKER_FLAGS " -fsanitize=address,undefined")
  endforeach()
endif()
