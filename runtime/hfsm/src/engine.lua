
---------------------------------------------------------------------------
-- The stepping engine
---------------------------------------------------------------------------

-- Machine definitions are built once per version of this file and kept.
HFSM = HFSM or {}
local S = HFSM[PROJECT]
if S == nil then
  S = { path = {} }
  HFSM[PROJECT] = S
end
if S.version ~= VERSION then
  S.M = build()
  S.version = VERSION
end
local M = S.M

-- Raise an error that names the fragment and the line inside it, keeping
-- the position in this file in front (the robot maps it to the project).
local function raise(kind, where, frag, err)
  local msg = tostring(err)
  local file, line, text = msg:match("^([^\n]-):(%d+): (.*)$")
  line = tonumber(line)
  if line and line >= frag.first and line <= frag.last then
    error(string.format("%s:%d: %s: %s %s, line %d: %s", file, line, PROJECT, kind, where, line - frag.first + 1, text), 0)
  end
  error(string.format("%s: %s %s: %s", PROJECT, kind, where, msg), 0)
end

-- The active path down to `level`, for error messages.
local function path_to(level)
  local p = { ROOT }
  for k = 1, level do p[#p + 1] = S.path[k] end
  return table.concat(p, "/")
end

-- Enter `machine` at depth `level`: its initial state, recursively down
-- to a plain state. Deeper levels of the path are left.
local function enter(level, machine)
  for k = #S.path, level, -1 do S.path[k] = nil end
  local name = machine
  while true do
    local m = M[name]
    S.path[level] = m.initial
    local sub = m.states[m.initial].machine
    if sub == nil then return end
    level, name = level + 1, sub
  end
end

-- Keep the stored path as far as it still exists (after a reload of this
-- file), entering initial states below that. True when a state was entered.
local function repair()
  local name, level = ROOT, 1
  while true do
    local m = M[name]
    local st = S.path[level] and m.states[S.path[level]]
    if st == nil then
      enter(level, name)
      return true
    end
    if st.machine == nil then
      for k = #S.path, level + 1, -1 do S.path[k] = nil end
      return false
    end
    name, level = st.machine, level + 1
  end
end

-- 1. Initial entry where needed.
local entered = repair()

-- 2. Transitions, outermost level first, each machine's in checking order;
-- the first that returns true fires, and no other is tested.
local tested = {}
local name = ROOT
local leaf_machine = ROOT
for level = 1, #S.path do
  local m = M[name]
  local active = S.path[level]
  local fired = false
  for _, t in ipairs(m.transitions) do
    if t.from == active then
      local ok, result = pcall(t.guard)
      if not ok then
        raise("transition", name .. "/" .. t.name .. " (from " .. path_to(level) .. ")", t, result)
      end
      local fire = result == true
      tested[#tested + 1] = { level = level, machine = name, name = t.name, from = t.from, to = t.to, result = fire }
      if fire then
        S.path[level] = t.to
        for k = #S.path, level + 1, -1 do S.path[k] = nil end
        local sub = m.states[t.to].machine
        if sub then enter(level + 1, sub) end
        entered = true
        fired = true
        break
      end
    end
  end
  if fired then break end
  local sub = m.states[active].machine
  if sub == nil then break end
  name = sub
end

-- 3. Report the active path (and whether a state was entered, which
-- restarts getBehaviorInfo), then run the active plain state's code.
local parts = { ROOT }
for k = 1, #S.path do
  parts[#parts + 1] = S.path[k]
  if k < #S.path then leaf_machine = M[leaf_machine].states[S.path[k]].machine end
end
chaos.setHfsmState(table.concat(parts, "/"), entered)
if chaos.setHfsmTransitions then chaos.setHfsmTransitions(tested) end
local leaf_name = S.path[#S.path]
local leaf = M[leaf_machine].states[leaf_name]
local ok, err = pcall(leaf.code)
if not ok then
  local where, at = leaf_machine .. "/" .. leaf_name, table.concat(parts, "/")
  if at ~= where then where = where .. " (at " .. at .. ")" end
  raise("state", where, leaf, err)
end
