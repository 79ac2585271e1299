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

fuzzy.rule(fuzzy.AND(away, fuzzy.up(hx, 500, 1000)), GO, "fast")
fuzzy.rule(fuzzy.AND(away, fuzzy.tri(hx, 150, 450, 900)), GO, "medium")
fuzzy.rule(fuzzy.AND(away, fuzzy.tri(hx, 20, 120, 250)), GO, "slow")
fuzzy.rule(fuzzy.OR(fuzzy.NOT(away), fuzzy.tri(hx, -40, 0, 40)), GO, "stop")
fuzzy.rule(fuzzy.AND(away, fuzzy.down(hx, -250, -30)), GO, "back")

fuzzy.rule(fuzzy.AND(away, fuzzy.up(hy, 150, 400)), STRAFE, "left_fast")
fuzzy.rule(fuzzy.AND(away, fuzzy.tri(hy, 10, 100, 250)), STRAFE, "left")
fuzzy.rule(fuzzy.OR(fuzzy.NOT(away), fuzzy.tri(hy, -30, 0, 30)), STRAFE, "none")
fuzzy.rule(fuzzy.AND(away, fuzzy.tri(hy, -250, -100, -10)), STRAFE, "right")
fuzzy.rule(fuzzy.AND(away, fuzzy.down(hy, -400, -150)), STRAFE, "right_fast")

-- Face the field (heading 0).
local err = -pos.theta
fuzzy.rule(fuzzy.up(err, 40, 90), TURN, "left_fast")
fuzzy.rule(fuzzy.tri(err, 5, 25, 60), TURN, "left")
fuzzy.rule(fuzzy.tri(err, -6, 0, 6), TURN, "none")
fuzzy.rule(fuzzy.tri(err, -60, -25, -5), TURN, "right")
fuzzy.rule(fuzzy.down(err, -90, -40), TURN, "right_fast")

fuzzy.need(fuzzy.down(pos.quality, 0.3, 0.7), NET2)
