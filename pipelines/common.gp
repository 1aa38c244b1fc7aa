# Shared gnuplot settings. Called with fmt = 'png' or 'pdf', out = the file, and
# w, h the size in inches (96 pixels per inch in PNG).
if (!exists("w")) w = 8
if (!exists("h")) h = 6
if (fmt eq 'png') {
    set terminal pngcairo enhanced size w*100, h*100 font 'Sans,11' linewidth 1.3
} else {
    set terminal pdfcairo enhanced size w, h font 'Sans,9' linewidth 1.1
}
set output out
set encoding utf8
set style fill solid 1.0 noborder
set key box opaque samplen 2 spacing 1.1 font ',9'
set grid lc rgb '#dddddd'
# Colour scales: magma for magnitudes, a blue-white-red one for signed fields.
magma = "defined (0 '#000004', 1 '#3b0f70', 2 '#8c2981', 3 '#de4968', 4 '#fe9f6d', 5 '#fcfdbf')"
diverging = "defined (0 '#2166ac', 1 '#67a9cf', 2 '#f7f7f7', 3 '#ef8a62', 4 '#b2182b')"
# A map: the full grid x y dx dy value (map.awk) as an image of filled cells; empty
# cells (NaN) are transparent over a grey background.
map_using = "u 1:2:5"
map_style = "w image"
# Set the x and y ranges to the cell of the map file named by mapfile, and the grey
# background of empty cells (@map_range).
map_range = "stats mapfile u ($1-$3):($2-$4) nooutput; xa = STATS_min_x; ya = STATS_min_y; stats mapfile u ($1+$3):($2+$4) nooutput; set xrange [xa:STATS_max_x]; set yrange [ya:STATS_max_y]; set object 99 rect from graph 0,0 to graph 1,1 behind fc rgb '#b0b0b0' fs solid noborder"
