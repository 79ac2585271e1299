-- searchball: the ball has not been seen for a while. Walk to where it was
-- last seen (the LPS keeps carrying that spot along), or to the field's
-- centre when it was never seen, and turn round there; the head scans.

local ball = chaos.lps_getLpo(BALL)
local gb = chaos.getGlobalBall()
local pos = chaos.gsGetMyPos()

-- The spot to walk to, field frame.
local h = math.rad(pos.theta)
local c, s = math.cos(h), math.sin(h)
local fx, fy = pos.x + c * ball.x - s * ball.y, pos.y + s * ball.x + c * ball.y
if gb.source == "none" then fx, fy = 0, 0 end
-- Not beyond the field lines (the ball was put back in, and a robot
-- whose centre leaves the field is penalised) nor into the own goal area.
local lx = math.max(-2450, math.min(2450, fx))
local ly = math.max(-1550, math.min(1550, fy))
if lx < -1800 and math.abs(ly) < 900 then lx = -1800 end
-- The spot, robot frame.
local dx, dy = lx - pos.x, ly - pos.y
local tx, ty = c * dx + s * dy, -s * dx + c * dy
local dist = math.sqrt(tx * tx + ty * ty)
local bearing = math.deg(math.atan(ty, tx))
local there = fuzzy.down(dist, 400, 700)

-- Head for the spot; turn round once there.
fuzzy.rule(fuzzy.AND(fuzzy.NOT(there), fuzzy.up(bearing, 25, 70)), TURN, "left_fast")
fuzzy.rule(fuzzy.AND(fuzzy.NOT(there), fuzzy.tri(bearing, 0, 25, 70)), TURN, "left")
fuzzy.rule(fuzzy.AND(fuzzy.NOT(there), fuzzy.tri(bearing, -25, 0, 25)), TURN, "none")
fuzzy.rule(fuzzy.AND(fuzzy.NOT(there), fuzzy.tri(bearing, -70, -25, 0)), TURN, "right")
fuzzy.rule(fuzzy.AND(fuzzy.NOT(there), fuzzy.down(bearing, -70, -25)), TURN, "right_fast")
fuzzy.rule(there, TURN, "left")

local aligned = fuzzy.down(math.abs(bearing), 20, 50)
fuzzy.rule(fuzzy.AND(fuzzy.NOT(there), aligned, fuzzy.up(dist, 700, 1200)), GO, "fast")
fuzzy.rule(fuzzy.AND(fuzzy.NOT(there), aligned, fuzzy.down(dist, 700, 1200)), GO, "medium")
fuzzy.rule(fuzzy.OR(there, fuzzy.NOT(aligned)), GO, "stop")
fuzzy.rule(fuzzy.ALWAYS, STRAFE, "none")

fuzzy.need(fuzzy.ALWAYS, BALL)
if pos.quality < 0.5 then chaos.trackLandMarks() end
