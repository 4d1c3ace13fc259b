# The LLVM layer. evaluator_ops.h serves three ways: compiled natively here,
# compiled to bitcode by clang-19 and embedded (the JIT links and inlines it),
# and embedded as text (emitted C includes it). Never contracted into fused
# multiply-adds (clang's default), so that all three round alike. Loops over
# an operation's n (T_n's recurrence) are not unrolled at run-time counts: the
# JIT inlines them with n known, unrolls them whole and vectorises the box loop
# around them, which a left-over remainder loop would stop.
find_program(ISOCLOUD_CLANG clang-19 REQUIRED)

set(ops ${CMAKE_CURRENT_SOURCE_DIR}/evaluator_ops.h)
set(bitcode ${CMAKE_CURRENT_BINARY_DIR}/evaluator_ops.bc)
add_custom_command(OUTPUT ${bitcode}
  COMMAND ${ISOCLOUD_CLANG} -O2 -fno-math-errno -ffp-contract=off -fno-vectorize -fno-slp-vectorize -mllvm -unroll-runtime=false -std=c99 -c -emit-llvm
    ${CMAKE_CURRENT_SOURCE_DIR}/evaluator_ops.c -o ${bitcode}
  DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/evaluator_ops.c ${ops}
  COMMENT "Compiling evaluator_ops.h to LLVM bitcode")

function(isocloud_embed input symbol)
  add_custom_command(OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/${symbol}.cpp
    COMMAND ${CMAKE_COMMAND} -DINPUT=${input} -DOUTPUT=${CMAKE_CURRENT_BINARY_DIR}/${symbol}.cpp -DSYMBOL=${symbol}
      -P ${PROJECT_SOURCE_DIR}/cmake/embed.cmake
    DEPENDS ${input} ${PROJECT_SOURCE_DIR}/cmake/embed.cmake)
endfunction()
isocloud_embed(${bitcode} isocloud_evaluator_ops_bitcode)
isocloud_embed(${ops} isocloud_evaluator_ops_text)

isocloud_layer(codegen
  SOURCES scalar_program.cpp kernels.cpp c_source.cpp compiled.cpp emit.cpp affine.cpp system.cpp
    temporaries.cpp output_file.cpp module_loader.cpp jit_module.cpp kernel_cache.cpp cached_kernels.cpp cache_writer.cpp
    evaluator.cpp native_evaluator.cpp interpreter_backend.cpp interval_interpreter.cpp emitted_c_backend.cpp
    ${CMAKE_CURRENT_BINARY_DIR}/isocloud_evaluator_ops_text.cpp
  DEPENDS isocloud::ir
  INTERNAL_HEADERS backends.h cache_writer.h cached_kernels.h c_source.h interval_interpreter.h jit_module.h system.h temporaries.h)
target_link_libraries(isocloud_codegen PRIVATE ${CMAKE_DL_LIBS})
target_compile_definitions(isocloud_codegen PRIVATE
  ISOCLOUD_MODULE_BUILD_DIR="${ISOCLOUD_MODULE_DIR}"
  ISOCLOUD_MODULE_INSTALL_DIR="${CMAKE_INSTALL_FULL_LIBDIR}/isocloud"
  ISOCLOUD_VERSION_TEXT="${PROJECT_VERSION}" ISOCLOUD_LLVM_VERSION="${LLVM_PACKAGE_VERSION}")

# codegen's LLVM half, a module opened on first use (module_loader.h). Only
# its entry point is exported: the copies of codegen and ir it links stay
# its own. It links the LLVM components it uses from their static archives,
# unused sections dropped, rather than the whole of libLLVM.so: opening it
# then takes 15 ms instead of 50 (libLLVM's relocations, for every target
# LLVM has), the greater part of a small surface's cold compile.
llvm_map_components_to_libnames(isocloud_llvm_components orcjit native passes bitreader linker)
isocloud_module(isocloud_jit
  SOURCES llvm/module_entry.cpp llvm/target.cpp llvm/loops.cpp llvm/program_builder.cpp llvm/kernel_builder.cpp
    llvm/jit_engine.cpp llvm/object_writer.cpp ${CMAKE_CURRENT_BINARY_DIR}/isocloud_evaluator_ops_bitcode.cpp
  DEPENDS isocloud_codegen ${isocloud_llvm_components})
target_link_options(isocloud_jit PRIVATE -Wl,--gc-sections)
separate_arguments(llvm_definitions NATIVE_COMMAND "${LLVM_DEFINITIONS}")
target_include_directories(isocloud_jit SYSTEM PRIVATE ${LLVM_INCLUDE_DIRS})
target_include_directories(isocloud_jit PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(isocloud_jit PRIVATE ${llvm_definitions})
