-- gkkeeparea: walk back to the keeper's home spot in front of the own net
-- and face the field.

local pos = chaos.gsGetMyPos()
local HOME_X, HOME_Y = -2450, 0

local h = math.rad(pos.theta)
local c, s = math.cos(h), math.sin(h)
local dx, dy = HOME_X - pos.x, HOME_Y - pos.y
local hx, hy = c * dx + s * dy, -s * dx + c * dy   -- home in the robot frame
local dist = math.sqrt(hx * hx + hy * hy)
local away = fuzzy.up(dist, 80, 250)

fuzzy.rule(fuzzy.AND(away, fuzzy.up(hx, 450, 1000)), GO, "fast")
fuzzy.rule(fuzzy.AND(away, fuzzy.tri(hx, 150, 450, 1000)), GO, "medium")
fuzzy.rule(fuzzy.AND(away, fuzzy.tri(hx, 0, 150, 450)), GO, "slow")
fuzzy.rule(fuzzy.OR(fuzzy.NOT(away), fuzzy.tri(hx, -200, 0, 150)), GO, "stop")
fuzzy.rule(fuzzy.AND(away, fuzzy.down(hx, -200, 0)), GO, "back")

fuzzy.rule(fuzzy.AND(away, fuzzy.up(hy, 120, 400)), STRAFE, "left_fast")
fuzzy.rule(fuzzy.AND(away, fuzzy.tri(hy, 0, 120, 400)), STRAFE, "left")
fuzzy.rule(fuzzy.OR(fuzzy.NOT(away), fuzzy.tri(hy, -120, 0, 120)), STRAFE, "none")
fuzzy.rule(fuzzy.AND(away, fuzzy.tri(hy, -400, -120, 0)), STRAFE, "right")
fuzzy.rule(fuzzy.AND(away, fuzzy.down(hy, -400, -120)), STRAFE, "right_fast")

-- Face the field (heading 0).
local err = -pos.theta
fuzzy.rule(fuzzy.up(err, 25, 80), TURN, "left_fast")
fuzzy.rule(fuzzy.tri(err, 0, 25, 80), TURN, "left")
fuzzy.rule(fuzzy.tri(err, -25, 0, 25), TURN, "none")
fuzzy.rule(fuzzy.tri(err, -80, -25, 0), TURN, "right")
fuzzy.rule(fuzzy.down(err, -80, -25), TURN, "right_fast")

fuzzy.need(fuzzy.down(pos.quality, 0.3, 0.7), NET2)
