// mien/mien.hpp — everything a game needs from the runtime, in one include.
#pragma once

#include "mien/bank.hpp"
#include "mien/emotion.hpp"
#include "mien/expresser.hpp"
#include "mien/facs.hpp"
#include "mien/limits.hpp"
#include "mien/preview.hpp"
#include "mien/result.hpp"
#include "mien/rig_map.hpp"
