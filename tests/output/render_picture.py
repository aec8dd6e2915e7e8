# Renders the picture of docs/output.md: a sidecar frame in ParaView, Point Gaussian, coloured by T.
#   pvbatch render_picture.py SIDECAR.xmf PICTURE.png [FRAME]   (under xvfb-run without a display)
import os, sys
from paraview.simple import *
r = OpenDataFile(os.path.abspath(sys.argv[1]))
times = list(r.TimestepValues)
v = CreateView("RenderView"); v.ViewSize = [800, 420]; v.OrientationAxesVisibility = 0
v.Background = [1, 1, 1]
d = Show(r, v); d.SetRepresentationType("Point Gaussian"); d.GaussianRadius = 0.42
ColorBy(d, ("POINTS", "temperature"))
lut = GetColorTransferFunction("temperature"); lut.ApplyPreset("Inferno (matplotlib)", True); lut.RescaleTransferFunction(0.0, 0.9)
bar = GetScalarBar(lut, v); bar.Title = "T"; bar.ComponentTitle = ""; bar.TitleColor = [0, 0, 0]; bar.LabelColor = [0, 0, 0]; d.SetScalarBarVisibility(v, True)
v.ViewTime = times[int(sys.argv[3])] if len(sys.argv) > 3 else times[-1]
v.InteractionMode = "2D"; v.ResetCamera(); v.CameraParallelScale *= 0.8
Render(v); SaveScreenshot(sys.argv[2], v, ImageResolution=[800, 420])
print("time", v.ViewTime)
