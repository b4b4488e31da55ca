// The translation unit that carries the test programs' precompiled header (tests/CMakeLists.txt,
// LRNAV_TEST_PCH): GoogleTest and GoogleMock, parsed once per build tree.
