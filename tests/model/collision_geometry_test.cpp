// placeholder, filled once the primitive fit is in
#include <gtest/gtest.h>
