// Must not compile: runtime/ is below render/, so it cannot see render's headers.
#include "isocloud/render/renderer.h"
