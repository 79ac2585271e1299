/* A minimal stand-alone Lua 5.4 for the tests of ThinkingCap Studio:
 *   stocklua lua FILE [ARGS...]   run FILE (as `lua FILE ARGS...`)
 *   stocklua luac -p FILE...      only compile each FILE (as `luac -p`)
 * Files are loaded with luaL_loadfile, as the official programs do (a
 * byte-order mark and a first '#' line are skipped). Errors go to stderr
 * as "lua: MESSAGE" / "luac: MESSAGE", with exit status 1. */

#include <stdio.h>
#include <string.h>

#include "lua.h"
#include "lualib.h"
#include "lauxlib.h"

static int report(const char *prog, lua_State *L) {
  const char *msg = lua_tostring(L, -1);
  fprintf(stderr, "%s: %s\n", prog, msg ? msg : "(error object is not a string)");
  fflush(stderr);
  return 1;
}

static int traceback(lua_State *L) {
  const char *msg = lua_tostring(L, 1);
  luaL_traceback(L, L, msg ? msg : "(error object is not a string)", 1);
  return 1;
}

static int run_lua(int argc, char **argv) {
  lua_State *L = luaL_newstate();
  int status, i;
  if (L == NULL) {
    fprintf(stderr, "lua: cannot create a state: not enough memory\n");
    return 1;
  }
  luaL_openlibs(L);
  lua_createtable(L, argc, 1);
  for (i = 0; i < argc; i++) {
    lua_pushstring(L, argv[i]);
    lua_rawseti(L, -2, i);
  }
  lua_setglobal(L, "arg");
  lua_pushcfunction(L, traceback);
  status = luaL_loadfile(L, argv[0]);
  if (status == LUA_OK) {
    for (i = 1; i < argc; i++) lua_pushstring(L, argv[i]);
    status = lua_pcall(L, argc - 1, 0, 1);
  }
  if (status != LUA_OK) {
    report("lua", L);
    lua_close(L);
    return 1;
  }
  lua_close(L);
  return 0;
}

static int run_luac(int argc, char **argv) {
  lua_State *L = luaL_newstate();
  int i;
  if (L == NULL) {
    fprintf(stderr, "luac: cannot create a state: not enough memory\n");
    return 1;
  }
  for (i = 0; i < argc; i++) {
    if (luaL_loadfile(L, argv[i]) != LUA_OK) {
      report("luac", L);
      lua_close(L);
      return 1;
    }
    lua_pop(L, 1);
  }
  lua_close(L);
  return 0;
}

int main(int argc, char **argv) {
  if (argc >= 3 && strcmp(argv[1], "lua") == 0) return run_lua(argc - 2, argv + 2);
  if (argc >= 4 && strcmp(argv[1], "luac") == 0 && strcmp(argv[2], "-p") == 0)
    return run_luac(argc - 3, argv + 3);
  fprintf(stderr, "usage: %s lua FILE [ARGS...] | %s luac -p FILE...\n", argv[0], argv[0]);
  return 2;
}
