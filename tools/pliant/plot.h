// plot.h — PNG plot of a Pareto sweep: length vs deformation, path classes labelled.
#pragma once

#include <string>

#include "pliant/core/image.h"
#include "pliant/planners/sweep.h"

namespace pliant::tools {

core::Image plot_pareto(const planners::SweepResult& sweep, const std::string& title);

}  // namespace pliant::tools
