#pragma once
// InputError lives in the base layer (base/input_error.h); this header forwards to it for the
// learner's sources, which include it under its former name.
#include "base/input_error.h"
