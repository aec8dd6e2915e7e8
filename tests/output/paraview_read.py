# Run by check_paraview.py under pvbatch: opens a mesotherm XDMF sidecar with ParaView's own
# choice of reader (as File > Open does), renders the last frame coloured by temperature to a PNG,
# checks that the picture shows the particles in the colour map's colours of their temperatures
# (and that the same count is zero for the same scene with the particles hidden), and saves what
# ParaView read of every frame to an .npz for comparison with h5py.
#   pvbatch --force-offscreen-rendering paraview_read.py SIDECAR.xmf PICTURE.png READ.npz [...]
# (more sidecars, three arguments each, share one pvbatch start-up)
# (h5py is not imported here: loading it into pvbatch breaks rendering under Xvfb.)
import os
import sys

import numpy
from paraview import servermanager
from paraview.simple import ColorBy, CreateView, GetColorTransferFunction, Hide, OpenDataFile, Render, \
    SaveScreenshot, Show
from vtkmodules.util.numpy_support import vtk_to_numpy
from vtkmodules.vtkIOImage import vtkPNGReader

SIZE = [400, 300]
# Set explicitly: ParaView 5.11 ignores view.Background unless UseColorPaletteForBackground = 0
# and then paints the palette's grey, which a "not background" count would take for drawing.
BACKGROUND = (1.0, 1.0, 1.0)
# Xdmf3ReaderS reads the sidecar's points but no cells, and the "Points" and "Surface"
# representations draw cells: only "Point Gaussian" (one splat per point) shows the particles.
# "Plain circle" splats are unlit, so their pixels are the colour map's colours.
REPRESENTATION, SHADER, RADIUS = "Point Gaussian", "Plain circle", 0.3  # radius: lattice spacing 1
COLOUR_TOLERANCE = 6  # per 0..255 channel: rounding and the colour map's 256-entry texture
MINIMUM_PIXELS = 100  # of each end colour; one particle's splat covers about 300 (docs/output.md)


def fail(message):
    print("paraview_read: FAIL: " + message)
    sys.exit(1)


def picture_pixels(png_path):
    image_reader = vtkPNGReader()
    image_reader.SetFileName(png_path)
    image_reader.Update()
    return vtk_to_numpy(image_reader.GetOutput().GetPointData().GetScalars())[:, :3].astype(int)


def render_both(reader, time, png_path):
    """The last frame's picture, then the same scene with the particles hidden (the control the
    count must find empty). Returns the two pixel arrays (N x 3, 0..255) and a copy of the colour
    map as it was drawn (the next sidecar rescales the shared 'temperature' map)."""
    view = CreateView("RenderView")
    view.ViewSize = SIZE
    view.OrientationAxesVisibility = 0
    view.UseColorPaletteForBackground = 0
    view.Background = list(BACKGROUND)
    view.ViewTime = time
    display = Show(reader, view)
    display.SetRepresentationType(REPRESENTATION)
    display.ShaderPreset = SHADER
    display.GaussianRadius = RADIUS
    ColorBy(display, ("POINTS", "temperature"))
    display.RescaleTransferFunctionToDataRange(False, True)
    view.ResetCamera()
    Render(view)
    SaveScreenshot(png_path, view, ImageResolution=SIZE)
    drawn = picture_pixels(png_path)
    Hide(reader, view)
    Render(view)
    empty_path = png_path[:-len(".png")] + "-empty.png"
    SaveScreenshot(empty_path, view, ImageResolution=SIZE)
    lut = GetColorTransferFunction("temperature").GetClientSideObject()
    colour_map = lut.NewInstance()
    colour_map.DeepCopy(lut)
    return drawn, picture_pixels(empty_path), colour_map


def colour_map_colours(colour_map, temperatures):
    """The colour map's colour of each value (0..255), as the mapper looks it up."""
    rgb = [0.0, 0.0, 0.0]

    def colour(temperature):
        colour_map.GetColor(float(temperature), rgb)
        return numpy.rint(numpy.array(rgb) * 255)
    return numpy.array([colour(t) for t in temperatures])


def near(pixels, colour):
    return numpy.abs(pixels - colour).max(axis=1) <= COLOUR_TOLERANCE


def check_picture(drawn, empty, colour_map, temperatures, png_path):
    """The particles drawn in their temperatures' colours, the coldest's and the hottest's among
    them (a picture in one colour fails: not coloured by temperature); with the particles hidden,
    only the background set and none of those colours."""
    values = numpy.unique(temperatures)  # sorted: the coldest first, the hottest last
    if len(values) < 2:
        fail("the frame has one temperature: a picture in one colour would pass for coloured by temperature")
    colours = colour_map_colours(colour_map, values)
    background = numpy.rint(numpy.array(BACKGROUND) * 255)
    if near(colours, background).any():
        fail("a temperature's colour is the background's")
    in_colours = [numpy.zeros(len(pixels), dtype=bool) for pixels in (drawn, empty)]
    for colour in numpy.unique(colours, axis=0):
        for mask, pixels in zip(in_colours, (drawn, empty)):
            mask |= near(pixels, colour)
    count, empty_count = (int(mask.sum()) for mask in in_colours)
    cold, hot = (int(near(drawn, colour).sum()) for colour in (colours[0], colours[-1]))
    print("picture: %s: %d of %d pixels in the colours of the frame's temperatures (coldest %d, hottest %d "
          "for T = %g .. %g); %d with the particles hidden"
          % (png_path, count, len(drawn), cold, hot, values[0], values[-1], empty_count))
    if not near(empty, background).all():
        fail("the scene without particles is not all the background colour set")
    if empty_count != 0:
        fail("the count finds colour-map pixels in the scene without particles")
    if min(cold, hot) < MINIMUM_PIXELS:
        fail("the picture does not show the coldest and the hottest particles in their colours")


def open_sidecar(xmf_path):
    """ParaView's reader of the sidecar and its time steps."""
    reader = OpenDataFile(xmf_path)
    if reader is None:
        fail("ParaView finds no reader for " + xmf_path)
    values = reader.TimestepValues
    return reader, [float(t) for t in values] if hasattr(values, "__len__") else [float(values)]


def read_frames(reader, times):
    """What ParaView reads of every frame: points and point arrays, by name and frame."""
    read = {"reader": numpy.array(reader.GetXMLName()), "times": numpy.array(times)}
    for k, time in enumerate(times):
        reader.UpdatePipeline(time)
        data = servermanager.Fetch(reader)
        read["points_%d" % k] = numpy.array(vtk_to_numpy(data.GetPoints().GetData())) if data.GetPoints() else numpy.zeros((0, 3))
        point_data = data.GetPointData()
        for i in range(point_data.GetNumberOfArrays()):
            read["%s_%d" % (point_data.GetArrayName(i), k)] = numpy.array(vtk_to_numpy(point_data.GetArray(i)))
    return read


def main():
    """One or more sidecars (SIDECAR.xmf PICTURE.png READ.npz each) in one pvbatch: one start-up."""
    arguments = sys.argv[1:]
    if not arguments or len(arguments) % 3:
        fail("usage: paraview_read.py SIDECAR.xmf PICTURE.png READ.npz [SIDECAR.xmf PICTURE.png READ.npz ...]")
    sidecars = [(os.path.abspath(arguments[i]), arguments[i + 1], arguments[i + 2])
                for i in range(0, len(arguments), 3)]
    opened = [open_sidecar(xmf_path) for xmf_path, _, _ in sidecars]
    # Every picture before any data is fetched (a first render after servermanager.Fetch can fail).
    pictures = [render_both(reader, times[-1], png_path)
                for (reader, times), (_, png_path, _) in zip(opened, sidecars)]
    for (reader, times), (drawn, empty, colour_map), (xmf_path, png_path, npz_path) in zip(opened, pictures, sidecars):
        read = read_frames(reader, times)
        last_temperature = "temperature_%d" % (len(times) - 1)
        if last_temperature not in read:
            fail("%s: ParaView has no 'temperature' array to colour by" % xmf_path)
        check_picture(drawn, empty, colour_map, read[last_temperature], png_path)
        numpy.savez(npz_path, **read)
        print("paraview_read: %s: %s, %d frames" % (xmf_path, reader.GetXMLName(), len(times)))


main()
