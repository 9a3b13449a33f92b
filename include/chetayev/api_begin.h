/* Opens a public header's declarations: what follows is exported from the shared library,
 * which is built with hidden visibility (docs/style.md, "Public surface"). Paired with
 * chetayev/api_end.h; no include guard, it is included once in every public header. */
#if defined(__GNUC__)
#pragma GCC visibility push(default)
#endif
