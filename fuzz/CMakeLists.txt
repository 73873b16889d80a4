# Fuzz targets (libFuzzer, clang only), built with FROTH_FUZZ=ON and the sanitizers, and their
# seed corpora, made by the build with the froth program of the same build. scripts/tests/fuzz.sh
# configures, builds and runs them.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "FROTH_FUZZ needs clang (libFuzzer): CXX=clang++ CC=clang")
endif()
foreach(t snapshot scene resume)
  add_executable(fuzz_${t} fuzz_${t}.cpp)
  target_link_libraries(fuzz_${t} PRIVATE froth_app)
  target_link_options(fuzz_${t} PRIVATE -fsanitize=fuzzer)
endforeach()

set(corpus ${CMAKE_CURRENT_BINARY_DIR}/corpus)
add_custom_command(
  OUTPUT ${corpus}/stamp
  COMMAND ${CMAKE_COMMAND} -E make_directory ${corpus}/snapshot ${corpus}/scene ${corpus}/resume
  COMMAND $<TARGET_FILE:froth> generate --bubbles 30 --seed 1 -o ${corpus}/snapshot/random30.h5 --force
  COMMAND $<TARGET_FILE:froth> generate --bubbles 12 --lattice hex -o ${corpus}/snapshot/hex12.h5 --force
  COMMAND $<TARGET_FILE:froth> generate --bubbles 60 --seed 2 --lloyd 3 -o ${corpus}/snapshot/lloyd60.h5 --force
  COMMAND ${CMAKE_COMMAND} -E copy ${PROJECT_SOURCE_DIR}/data/scenes/demo.ini
          ${PROJECT_SOURCE_DIR}/data/scenes/long.ini ${PROJECT_SOURCE_DIR}/data/scenes/reference.ini
          ${corpus}/scene/
  COMMAND $<TARGET_FILE:froth> run ${PROJECT_SOURCE_DIR}/data/scenes/demo.ini -o ${corpus}/run --force
          --set froth.bubbles=30 --set stop.t_tilde=0 --set stop.steps=40 --set output.checkpoint_steps=20
  COMMAND ${CMAKE_COMMAND} -E copy ${corpus}/run/checkpoint.h5 ${corpus}/resume/checkpoint.h5
  COMMAND ${CMAKE_COMMAND} -E copy ${corpus}/run/scene.ini ${corpus}/scene/resolved.ini
  COMMAND ${CMAKE_COMMAND} -E touch ${corpus}/stamp
  DEPENDS froth
  COMMENT "fuzz seed corpora")
add_custom_target(fuzz_corpus ALL DEPENDS ${corpus}/stamp)
