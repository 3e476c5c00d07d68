// mien/mien.hpp — everything a game needs from the runtime, in one include. Tools-facing
// headers (mien/tools/) and the CPU deformer (mien/deformer.hpp, target mien::deformer)
// are included separately.
#pragma once

#include "mien/bank.hpp"
#include "mien/emotion.hpp"
#include "mien/expresser.hpp"
#include "mien/facs.hpp"
#include "mien/limits.hpp"
#include "mien/result.hpp"
#include "mien/rig_map.hpp"
