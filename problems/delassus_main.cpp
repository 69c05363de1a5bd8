#include <cstdio>
int main() { std::puts("delassus"); return 0; }
