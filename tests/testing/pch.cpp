// The translation unit that builds the tests' shared precompiled header
// (asaa_test_pch in cmake/AsaaOptions.cmake); nothing of its own.
