-- gkkeepbarea: keep inside the goal area while cutting the ball: come back
-- when too far out, too deep or too far to a side. Sets nothing while the
-- keeper is inside its band (so it does not dilute gkcutb's strafing).

local pos = chaos.gsGetMyPos()
local DEPTH, HALF = -2450, 450       -- band centre (x) and half width (y), mm

-- Correction in the field frame, then in the robot frame.
local cx = DEPTH - pos.x
local cy = 0
if pos.y > HALF then cy = HALF - pos.y elseif pos.y < -HALF then cy = -HALF - pos.y end
local h = math.rad(pos.theta)
local c, s = math.cos(h), math.sin(h)
local fx, fy = c * cx + s * cy, -s * cx + c * cy

fuzzy.rule(fuzzy.up(fx, 100, 300), GO, "medium")
fuzzy.rule(fuzzy.tri(fx, 60, 150, 300), GO, "slow")
fuzzy.rule(fuzzy.down(fx, -300, -100), GO, "back")
fuzzy.rule(fuzzy.up(fy, 40, 200), STRAFE, "left")
fuzzy.rule(fuzzy.down(fy, -200, -40), STRAFE, "right")
fuzzy.rule(fuzzy.AND(fuzzy.up(math.abs(fy), 150, 300), fuzzy.up(math.abs(fx), 150, 300)), STRAFE, "none")
