// A variant's place on the two objectives: its mean gains, in %, over the cases (the cost's and
// the accuracy's as the target config names them; larger is better on both).
#pragma once

namespace kfgi {

struct Objectives {
  double cost = 0, accuracy = 0;  // mean cost gain and mean accuracy gain
};

}  // namespace kfgi
