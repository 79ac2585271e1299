-- gkkeepbarea: keep to the keeper's depth (the front line of the own
-- penalty area) while cutting the ball: come back when too far out, step
-- forward when too deep. Its GO rules cover every position (stop inside
-- the band), so its output changes smoothly.

local pos = chaos.gsGetMyPos()
-- Band centre (x), mm: the front line of the own penalty area, 650 mm
-- out. Standing on the line from the ball to the net, a keeper further out
-- narrows the angle: a shot at a corner passes closer to it, so it needs a
-- shorter step sideways, and that outweighs the shorter time it has.
-- `robot scenario shots`, seeds 6-105: 86 % saved 250 mm out, 90 % here.
local DEPTH = -2050

-- Correction in the field frame, then along the robot's heading.
local cx = DEPTH - pos.x
local h = math.rad(pos.theta)
local fx = math.cos(h) * cx

-- A fuzzy partition of the correction: stop inside the band.
fuzzy.rule(fuzzy.up(fx, 150, 400), GO, "medium")
fuzzy.rule(fuzzy.tri(fx, 0, 150, 400), GO, "slow")
fuzzy.rule(fuzzy.tri(fx, -150, 0, 150), GO, "stop")
fuzzy.rule(fuzzy.tri(fx, -400, -150, 0), GO, "back")
fuzzy.rule(fuzzy.down(fx, -400, -150), GO, "back")
