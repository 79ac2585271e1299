-- gkclearb: the ball is known — cut it off from the own net while it is
-- away or outside the penalty area; go for it and clear it when it is
-- close and inside the area (align with NET1, then kick).

local ball = chaos.lps_getLpo(BALL)
local net = chaos.lps_getLpo(NET1)
local gb = chaos.getGlobalBall()

-- The keeper's zone: its penalty area (x from -2700 to -2050, |y| < 650)
-- and the strip in front of it, where the keeper stands (gkkeepbarea), so
-- a ball that reaches it there is cleared rather than cut off until it
-- slips past. Near: within about half a metre (a still ball further out
-- is left alone, so a shot from it finds the keeper in place).
local inArea = fuzzy.AND(fuzzy.down(gb.x, -1800, -1500), fuzzy.down(math.abs(gb.y), 650, 1000))
local near = fuzzy.down(ball.rho, 400, 700)
-- Not when the ball sits on the goal line: the keeper cannot get behind it.
local offLine = fuzzy.up(gb.x, -2600, -2450)
-- Nor while it rolls towards the own net: cut it off first.
local vel = chaos.getBallVel()
local rollingIn = fuzzy.up(-vel.vx, 150, 350)
local attack = fuzzy.AND(inArea, near, offLine, fuzzy.NOT(rollingIn))
local close = fuzzy.down(ball.rho, 350, 550)

-- The ball out of sight (beyond the camera's reach, unseen for a
-- second, vouched for by no teammate): set by `goalkeeper`, which runs
-- this behavior.
local outOfSight = chaos.getGlobal("BALL_OUT_OF_SIGHT") or 0

local diff = net.theta - ball.theta
if diff > 180 then diff = diff - 360 elseif diff < -180 then diff = diff + 360 end
local aligned = fuzzy.down(math.abs(diff), 15, 60)

fuzzy.use(fuzzy.NOT(attack), "gkcutb")
fuzzy.use(fuzzy.NOT(attack), "gkkeepbarea")
fuzzy.use(fuzzy.AND(attack, fuzzy.NOT(close)), "go2ball")
fuzzy.use(fuzzy.AND(attack, close, fuzzy.NOT(aligned)), "alignbnet1")
fuzzy.use(fuzzy.AND(attack, close, aligned), "dokick")
fuzzy.need(fuzzy.NOT(outOfSight), BALL)
