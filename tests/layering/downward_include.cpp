// Must compile: scene/ sees the public headers of every layer below it.
#include "isocloud/codegen/evaluator.h"
#include "isocloud/ir/graph.h"
#include "isocloud/parser/library.h"
#include "isocloud/render/renderer.h"
#include "isocloud/runtime/engine.h"
