// The EvITE embedded controller library: include this one header.
#pragma once

#include "evite/controller/clustering.hpp"
#include "evite/controller/controller.hpp"
#include "evite/controller/entropy.hpp"
#include "evite/controller/rng.hpp"
#include "evite/controller/status.hpp"
#include "evite/controller/table_file.hpp"
#include "evite/controller/table_format.hpp"
