// Linked into the binaries that open an OpenGL context: Mesa's driver is dlopen'ed and,
// at exit, dlclose'd, after which LeakSanitizer finds a few hundred bytes it allocated
// and can no longer attribute to any module (so no suppression by name matches them).
// Keeping every library loaded until the process ends leaves those blocks reachable
// from their module and the report clean; nothing else in these programs unloads a
// library.
extern "C" int dlclose(void*) { return 0; }
