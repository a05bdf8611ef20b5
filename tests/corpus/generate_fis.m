% Makes the reference outputs of the .fis files of the corpus (tests/corpus/fis/NAME.reference.csv)
% with Octave's fuzzy-logic-toolkit (Debian package octave-fuzzy-logic-toolkit, 0.4.6), the tool
% that owns the format here: readfis + evalfis (101 points, its default) on input rows inside
% the ranges (evalfis refuses others): every input's minimum, middle and maximum, then 60
% uniform points (Octave's rand with a fixed seed). Run from tests/corpus/:
%   octave --no-gui --quiet generate_fis.m
% Numbers are written with 17 digits.
pkg load fuzzy-logic-toolkit
rand ('seed', 20240611);
files = dir ('fis/*.fis');
for k = 1:numel (files)
  path = ['fis/' files(k).name];
  try
    fis = readfis (path);
  catch err
    printf ('%s: Octave cannot read it (%s): no reference\n', path, err.message);
    continue;
  end_try_catch
  n = columns (fis.input);
  lo = zeros (1, n); hi = zeros (1, n);
  for j = 1:n
    lo(j) = fis.input(j).range(1);
    hi(j) = fis.input(j).range(2);
  endfor
  inputs = [lo; (lo + hi) / 2; hi];
  inputs = [inputs; repmat(lo, 60, 1) + rand(60, n) .* repmat(hi - lo, 60, 1)];
  try
    outputs = evalfis (inputs, fis);
  catch err
    printf ('%s: evalfis failed (%s): no reference\n', path, err.message);
    continue;
  end_try_catch
  out = [path(1:end-4) '.reference.csv'];
  fid = fopen (out, 'w');
  fprintf (fid, '# made by Octave %s fuzzy-logic-toolkit %s: readfis, evalfis\n', version (), '0.4.6');
  header = {};
  for j = 1:n
    header{end + 1} = fis.input(j).name;
  endfor
  for j = 1:columns (fis.output)
    header{end + 1} = fis.output(j).name;
  endfor
  fprintf (fid, '%s\n', strjoin (header, ','));
  for i = 1:rows (inputs)
    values = [inputs(i, :) outputs(i, :)];
    cells = arrayfun (@(v) sprintf ('%.17g', v), values, 'UniformOutput', false);
    cells(isnan (values)) = {'nan'};
    fprintf (fid, '%s\n', strjoin (cells, ','));
  endfor
  fclose (fid);
  printf ('%s: %d rows\n', out, rows (inputs));
endfor
