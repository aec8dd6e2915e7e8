# Run by check_paraview.py under pvbatch: opens a mesotherm XDMF sidecar with ParaView's own
# choice of reader (as File > Open does), renders the last frame to a PNG, checks the picture is
# not blank and saves what ParaView read of every frame to an .npz for comparison with h5py.
#   pvbatch --force-offscreen-rendering paraview_read.py SIDECAR.xmf PICTURE.png READ.npz
# (h5py is not imported here: loading it into pvbatch breaks rendering under Xvfb.)
import os
import sys

import numpy
from paraview import servermanager
from paraview.simple import ColorBy, CreateView, OpenDataFile, Render, SaveScreenshot, Show
from vtkmodules.util.numpy_support import vtk_to_numpy
from vtkmodules.vtkIOImage import vtkPNGReader


def fail(message):
    print("paraview_read: FAIL: " + message)
    sys.exit(1)


def drawn_pixels(png_path):
    image_reader = vtkPNGReader()
    image_reader.SetFileName(png_path)
    image_reader.Update()
    pixels = vtk_to_numpy(image_reader.GetOutput().GetPointData().GetScalars())[:, :3]
    return int((pixels != 255).any(axis=1).sum()), len(pixels)


def render(reader, time, png_path):
    view = CreateView("RenderView")
    view.ViewSize = [400, 300]
    view.OrientationAxesVisibility = 0
    view.Background = [1.0, 1.0, 1.0]
    display = Show(reader, view)
    display.SetRepresentationType("Points")
    display.PointSize = 6
    ColorBy(display, ("POINTS", "temperature"))
    view.ViewTime = time
    view.ResetCamera()
    Render(view)
    SaveScreenshot(png_path, view, ImageResolution=[400, 300])


def main():
    xmf_path, png_path, npz_path = os.path.abspath(sys.argv[1]), sys.argv[2], sys.argv[3]
    reader = OpenDataFile(xmf_path)
    if reader is None:
        fail("ParaView finds no reader for " + xmf_path)
    values = reader.TimestepValues
    times = [float(t) for t in values] if hasattr(values, "__len__") else [float(values)]
    # Render before fetching data (a first render after servermanager.Fetch can fail).
    render(reader, times[-1], png_path)
    drawn, total = drawn_pixels(png_path)
    print("picture: %s, %d of %d pixels drawn" % (png_path, drawn, total))
    if drawn < 50:
        fail("the rendered picture is blank")

    read = {"reader": numpy.array(reader.GetXMLName()), "times": numpy.array(times)}
    for k, time in enumerate(times):
        reader.UpdatePipeline(time)
        data = servermanager.Fetch(reader)
        read["points_%d" % k] = numpy.array(vtk_to_numpy(data.GetPoints().GetData())) if data.GetPoints() else numpy.zeros((0, 3))
        point_data = data.GetPointData()
        for i in range(point_data.GetNumberOfArrays()):
            read["%s_%d" % (point_data.GetArrayName(i), k)] = numpy.array(vtk_to_numpy(point_data.GetArray(i)))
    numpy.savez(npz_path, **read)
    print("paraview_read: %s: %s, %d frames" % (xmf_path, reader.GetXMLName(), len(times)))


main()
