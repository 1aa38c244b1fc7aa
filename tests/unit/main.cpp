// Catch2 v2 main: no tests here, one test file per library module beside it.
#define CATCH_CONFIG_MAIN
#include <catch2/catch.hpp>
