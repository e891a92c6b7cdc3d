// The one source of a precompiled header's object library
// (cmake/BisPrecompiled.cmake): CMake builds the PCH beside it.
