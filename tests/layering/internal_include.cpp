// Must not compile: plot_block.h is internal to runtime/, even for the layers above it.
#include "isocloud/runtime/plot_block.h"
