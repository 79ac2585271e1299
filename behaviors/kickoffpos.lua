-- kickoffpos: READY: walk to this robot's kick-off spot in the own half
-- (by role: the attacker just outside the centre circle, the defender in
-- front of the own penalty area, a supporter wide on its own side) and face
-- the opponent net, looking at landmarks on the way (robots left in an
-- illegal spot are placed by the referee, which costs localisation).

local pos = chaos.gsGetMyPos()
local role = chaos.getRole().role

local tx, ty = -1800, 0                      -- defender (and default)
if role == ROLE_ATTACKER then
  tx, ty = -650, 0
elseif role == ROLE_SUPPORTER then
  tx, ty = -1200, (pos.y >= 0) and 900 or -900
end

local h = math.rad(pos.theta)
local c, s = math.cos(h), math.sin(h)
local dx, dy = tx - pos.x, ty - pos.y
local fx, fy = c * dx + s * dy, -s * dx + c * dy   -- the spot, robot frame
local dist = math.sqrt(fx * fx + fy * fy)
local away = fuzzy.up(dist, 100, 300)

fuzzy.rule(fuzzy.AND(away, fuzzy.up(fx, 450, 1000)), GO, "fast")
fuzzy.rule(fuzzy.AND(away, fuzzy.tri(fx, 150, 450, 1000)), GO, "medium")
fuzzy.rule(fuzzy.AND(away, fuzzy.tri(fx, 0, 150, 450)), GO, "slow")
fuzzy.rule(fuzzy.OR(fuzzy.NOT(away), fuzzy.tri(fx, -200, 0, 150)), GO, "stop")
fuzzy.rule(fuzzy.AND(away, fuzzy.down(fx, -200, 0)), GO, "back")

fuzzy.rule(fuzzy.AND(away, fuzzy.up(fy, 120, 400)), STRAFE, "left_fast")
fuzzy.rule(fuzzy.AND(away, fuzzy.tri(fy, 0, 120, 400)), STRAFE, "left")
fuzzy.rule(fuzzy.OR(fuzzy.NOT(away), fuzzy.tri(fy, -120, 0, 120)), STRAFE, "none")
fuzzy.rule(fuzzy.AND(away, fuzzy.tri(fy, -400, -120, 0)), STRAFE, "right")
fuzzy.rule(fuzzy.AND(away, fuzzy.down(fy, -400, -120)), STRAFE, "right_fast")

-- Face the opponent net (heading 0).
local err = -pos.theta
fuzzy.rule(fuzzy.up(err, 25, 80), TURN, "left_fast")
fuzzy.rule(fuzzy.tri(err, 0, 25, 80), TURN, "left")
fuzzy.rule(fuzzy.tri(err, -25, 0, 25), TURN, "none")
fuzzy.rule(fuzzy.tri(err, -80, -25, 0), TURN, "right")
fuzzy.rule(fuzzy.down(err, -80, -25), TURN, "right_fast")

chaos.trackLandMarks()
