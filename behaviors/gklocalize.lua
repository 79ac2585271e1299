-- gklocalize: the keeper is not sure where it is — look at landmarks, get
-- out of the net if inside it, otherwise hold the home spot.

local pos = chaos.gsGetMyPos()
local inNet = fuzzy.down(pos.x, -2660, -2560)

fuzzy.use(fuzzy.ALWAYS, "gktracklms")
fuzzy.use(inNet, "gkkeepout")
fuzzy.use(fuzzy.NOT(inNet), "gkkeeparea")
