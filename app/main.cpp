#include <cstdio>

int main() { std::puts("sinew"); return 0; }
