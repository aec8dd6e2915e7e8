# Renders the pictures of docs/output.md: a sidecar frame in ParaView, Point Gaussian, coloured by T
# (or by ARRAY over [LO, HI]).
#   pvbatch render_picture.py SIDECAR.xmf PICTURE.png [FRAME [ARRAY LO HI]]   (under xvfb-run without a display)
import os, sys
from paraview.simple import *
r = OpenDataFile(os.path.abspath(sys.argv[1]))
times = list(r.TimestepValues)
v = CreateView("RenderView"); v.ViewSize = [800, 420]; v.OrientationAxesVisibility = 0
v.Background = [1, 1, 1]
d = Show(r, v); d.SetRepresentationType("Point Gaussian"); d.GaussianRadius = 0.42
array, lo, hi, title = (sys.argv[4], float(sys.argv[5]), float(sys.argv[6]), sys.argv[4]) if len(sys.argv) > 6 else ("temperature", 0.0, 0.9, "T")
ColorBy(d, ("POINTS", array))
lut = GetColorTransferFunction(array); lut.ApplyPreset("Inferno (matplotlib)", True); lut.RescaleTransferFunction(lo, hi)
bar = GetScalarBar(lut, v); bar.Title = title; bar.ComponentTitle = ""; bar.TitleColor = [0, 0, 0]; bar.LabelColor = [0, 0, 0]; d.SetScalarBarVisibility(v, True)
v.ViewTime = times[int(sys.argv[3])] if len(sys.argv) > 3 else times[-1]
v.InteractionMode = "2D"; v.ResetCamera(); v.CameraParallelScale *= 0.8
Render(v); SaveScreenshot(sys.argv[2], v, ImageResolution=[800, 420])
print("time", v.ViewTime)
