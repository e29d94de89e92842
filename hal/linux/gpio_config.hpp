#pragma once
// [gpio] section loader: declared with the data in bins/hal/gpio_params.hpp
// (implemented by the config module, firmware/config/load_gpio.cpp).
#include "bins/hal/gpio_params.hpp"
#include "gpio_discrete.hpp"
