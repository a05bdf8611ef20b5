% Makes the reference outputs of the .fis files of the corpus (tests/corpus/fis/NAME.reference.csv)
% with Octave's fuzzy-logic-toolkit (Debian package octave-fuzzy-logic-toolkit, 0.4.6), the tool
% that owns the format here: readfis + evalfis (101 points, its default) on input rows inside
% the ranges (evalfis refuses others): every input's minimum, middle and maximum, then 60
% uniform points (Octave's rand with a fixed seed). Run from tests/corpus/:
%   octave --no-gui --quiet generate_fis.m
% Numbers are written with 17 digits.
1;  % a script file, not a function file

function [fis, how] = read_normalised (path)
  how = '';
  try
    fis = readfis (path);
    evalfis (zeros (1, columns (fis.input)) + [fis.input.range](1:2:end), fis);
    return;
  catch
  end_try_catch
  counts = struct ('trimf', 3, 'trapmf', 4, 'gaussmf', 2, 'gauss2mf', 4, 'gbellmf', 3, 'sigmf', 2, ...
                   'dsigmf', 4, 'psigmf', 4, 'smf', 2, 'zmf', 2, 'pimf', 4, 'constant', 1);
  text = fileread (path);
  lines = strsplit (text, "\n");
  out = {};
  has_version = any (strncmp (strtrim (lines), 'Version', 7));
  for i = 1:numel (lines)
    line = regexprep (lines{i}, "\r$", '');
    tokens = regexp (line, "^(\\s*MF\\d+\\s*=\\s*'[^']*'\\s*:\\s*'([a-z0-9]+)'\\s*,\\s*\\[)([^\\]]*)(\\].*)$", 'tokens');
    if (! isempty (tokens) && isfield (counts, tokens{1}{2}))
      values = strsplit (strtrim (tokens{1}{3}));
      values = values(1:min (end, counts.(tokens{1}{2})));
      line = [tokens{1}{1} strjoin(values, ' ') tokens{1}{4}];
    endif
    out{end + 1} = line;
    if (! has_version && strncmp (strtrim (line), 'Type', 4))
      out{end + 1} = 'Version=2.0';
    endif
  endfor
  copy = [tempname() '.fis'];
  fid = fopen (copy, 'w');
  fprintf (fid, '%s\n', out{:});
  fclose (fid);
  try
    fis = readfis (copy);
    how = ' of a copy with a Version line and parameter lists cut to their length';
  catch err
    fis = [];
    how = err.message;
  end_try_catch
  delete (copy);
endfunction

pkg load fuzzy-logic-toolkit
rand ('seed', 20240611);
files = dir ('fis/*.fis');
for k = 1:numel (files)
  path = ['fis/' files(k).name];
  % Octave 0.4.6's readfis needs what old MATLAB files lack or pad (a Version line, exact
  % parameter counts): it reads a normalised copy, which MATLAB would read the same way
  % (docs/rulebase-fis.md: MATLAB ignores the padding; Version is not used by evaluation).
  [fis, how] = read_normalised (path);
  if (isempty (fis))
    printf ('%s: Octave cannot read it (%s): no reference\n', path, how);
    continue;
  endif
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
  fprintf (fid, '# made by Octave %s fuzzy-logic-toolkit %s: readfis%s, evalfis\n', version (), '0.4.6', how);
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
