-- gktracklms: the paper's perceptual behavior that keeps the keeper
-- localised: trackLandMarks() needs the landmarks the head can reach that
-- were seen least recently (or whose position is unknown, which makes
-- the camera scan), more the longer they have not been seen.

chaos.trackLandMarks()
