// Mesa 22.3's OSMesa leaks ~180 bytes per context it creates (its framebuffer bookkeeping is never
// freed; reproduced with a bare OSMesaCreateContextAttribs / MakeCurrent / DestroyContext loop, no
// Tessera code involved). Nothing leaks per frame. LeakSanitizer reads this hook in
// TESSERA_SANITIZE builds; in other builds nothing calls it.
extern "C" const char* __lsan_default_suppressions() { return "leak:libOSMesa.so\n"; }
