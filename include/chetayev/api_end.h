/* Closes the declarations opened by chetayev/api_begin.h; no include guard. */
#if defined(__GNUC__)
#pragma GCC visibility pop
#endif
