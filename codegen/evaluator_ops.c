/* Compiled to LLVM bitcode at build time: gives the interval operations of
   evaluator_ops.h external linkage so that the JIT can link and inline them. */
#define ISOCLOUD_IV_API
#include "evaluator_ops.h"
