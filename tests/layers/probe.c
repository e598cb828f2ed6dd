// probe.c - empty: the layer_include tests (tests/CMakeLists.txt) compile it in one layer's
// include context with -include HEADER, so the only code is the header's.
typedef int sinew_layer_probe;
