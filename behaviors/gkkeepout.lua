-- gkkeepout: get out of the own net when the keeper ended up inside it
-- or behind the goal line beside it (pushed, or following a ball along
-- the line): a centre beyond the line is leaving the field. Step towards
-- the field whatever the heading (forward and sideways), and turn to face
-- it.

local pos = chaos.gsGetMyPos()
local inNet = fuzzy.down(pos.x, -2660, -2560)
local err = -pos.theta

-- The way out (+x in the field), in the robot frame.
local h = math.rad(pos.theta)
local fx, fy = math.cos(h), -math.sin(h)

fuzzy.rule(fuzzy.AND(inNet, fuzzy.up(fx, 0.3, 0.7)), GO, "medium")
fuzzy.rule(fuzzy.AND(inNet, fuzzy.tri(fx, -0.3, 0, 0.3)), GO, "stop")
fuzzy.rule(fuzzy.AND(inNet, fuzzy.down(fx, -0.7, -0.3)), GO, "back")
fuzzy.rule(fuzzy.AND(inNet, fuzzy.up(fy, 0.3, 0.7)), STRAFE, "left")
fuzzy.rule(fuzzy.AND(inNet, fuzzy.tri(fy, -0.3, 0, 0.3)), STRAFE, "none")
fuzzy.rule(fuzzy.AND(inNet, fuzzy.down(fy, -0.7, -0.3)), STRAFE, "right")
fuzzy.rule(fuzzy.AND(inNet, fuzzy.up(err, 5, 40)), TURN, "left")
fuzzy.rule(fuzzy.AND(inNet, fuzzy.down(err, -40, -5)), TURN, "right")
fuzzy.rule(fuzzy.AND(inNet, fuzzy.tri(err, -8, 0, 8)), TURN, "none")
