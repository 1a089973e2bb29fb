// JointSensor moved to the core library (any Plant in sampled mode uses it); this header stays
// for code that includes it from the MuJoCo plant's folder.
#pragma once

#include "apfc/sim/joint_sensor.hpp"
