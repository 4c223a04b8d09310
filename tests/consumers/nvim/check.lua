-- Neovim's built-in LSP client against `missionc lsp` (run.sh beside this file runs it headless).
-- Opens $MISSION, a mission with one error announced by its `// expect: CODE LINE:COL`
-- annotation, and requires of the server, through the client:
--   - that diagnostic, on its line and column, with its code, as an error;
--   - a hover on the dwell `2 min` giving its SI value, 120 s;
--   - a formatting edit that, applied by the client, leaves the buffer equal to $FORMATTED
--     (what `missionc fmt` writes for the same file);
--   - a clean end: the client's shutdown and exit stop the server with status 0.
-- Exits 0 when all hold, 1 with a message otherwise. Works with Neovim 0.7 (`vim.lsp.start_client`,
-- Debian 12's) and later (`vim.lsp.start`).

local TIMEOUT_MS = 20000

local function env(name)
  local value = os.getenv(name)
  assert(value and value ~= "", "set " .. name)
  return value
end

local function read(path)
  local f = assert(io.open(path, "rb"))
  local text = f:read("*a")
  f:close()
  return text
end

-- The single result of a request to the one client, or an error naming the method.
local function request(bufnr, method, params)
  local answers, err = vim.lsp.buf_request_sync(bufnr, method, params, TIMEOUT_MS)
  assert(answers, method .. ": no answer (" .. tostring(err) .. ")")
  for _, answer in pairs(answers) do
    assert(not answer.err, method .. ": " .. vim.inspect(answer.err))
    return answer.result
  end
  error(method .. ": no client answered")
end

-- Hover contents as text (MarkupContent, a MarkedString or a list of them).
local function hover_text(contents)
  if type(contents) == "string" then
    return contents
  elseif contents.value then
    return contents.value
  end
  local parts = {}
  for _, c in ipairs(contents) do
    table.insert(parts, hover_text(c))
  end
  return table.concat(parts, "\n")
end

local function check()
  local missionc, mission, formatted = env("MISSIONC"), env("MISSION"), env("FORMATTED")
  vim.cmd("edit " .. vim.fn.fnameescape(mission))
  local bufnr = vim.api.nvim_get_current_buf()
  local lines = vim.api.nvim_buf_get_lines(bufnr, 0, -1, false)
  local code, line, col
  for _, l in ipairs(lines) do
    code, line, col = l:match("// expect: (%S+) (%d+):(%d+)")
    if code then
      break
    end
  end
  assert(code, mission .. " has no `// expect: CODE LINE:COL` annotation")
  line, col = tonumber(line), tonumber(col)

  local exit_code
  local config = {
    name = "missionc",
    cmd = { missionc, "lsp" },
    root_dir = vim.fn.fnamemodify(mission, ":p:h"),
    on_exit = function(code)
      exit_code = code
    end,
  }
  local id
  if vim.lsp.start then
    id = vim.lsp.start(config)
  else
    id = vim.lsp.start_client(config)
    assert(id, "vim.lsp.start_client failed")
    assert(vim.lsp.buf_attach_client(bufnr, id), "cannot attach the client")
  end
  assert(id, "the client did not start")

  -- The diagnostic, pushed after didOpen.
  local arrived = vim.wait(TIMEOUT_MS, function()
    return #vim.diagnostic.get(bufnr) > 0
  end, 20)
  assert(arrived, "no diagnostic within " .. TIMEOUT_MS .. " ms")
  local diagnostics = vim.diagnostic.get(bufnr)
  assert(#diagnostics == 1, "expected 1 diagnostic, got " .. vim.inspect(diagnostics))
  local d = diagnostics[1]
  local got_code = d.code or (d.user_data and d.user_data.lsp and d.user_data.lsp.code)
  assert(got_code == code, ("diagnostic code %s, expected %s"):format(tostring(got_code), code))
  assert(d.lnum + 1 == line and d.col + 1 == col,
    ("diagnostic at %d:%d, expected %d:%d"):format(d.lnum + 1, d.col + 1, line, col))
  assert(d.severity == vim.diagnostic.severity.ERROR, "the diagnostic is not an error")

  -- The hover on `2 min` (the file is ASCII: byte columns are UTF-16 columns).
  local uri = vim.uri_from_bufnr(bufnr)
  local hover_line, hover_col
  for i, l in ipairs(lines) do
    local at = l:find("dwell 2 min", 1, true)
    if at then
      hover_line, hover_col = i - 1, at + #"dwell " - 1
    end
  end
  assert(hover_line, "no `dwell 2 min` to hover")
  local hover = request(bufnr, "textDocument/hover",
    { textDocument = { uri = uri }, position = { line = hover_line, character = hover_col } })
  assert(hover and hover.contents, "no hover on `2 min`")
  local text = hover_text(hover.contents)
  assert(text:find("`2 min` = 120 s (SI)", 1, true), "hover on `2 min`: " .. text)

  -- The formatting edit, applied by the client.
  local edits = request(bufnr, "textDocument/formatting",
    { textDocument = { uri = uri }, options = { tabSize = 2, insertSpaces = true } })
  assert(edits and #edits > 0, "no formatting edit for a file that is not formatted")
  local client = vim.lsp.get_client_by_id(id)
  vim.lsp.util.apply_text_edits(edits, bufnr, client.offset_encoding or "utf-16")
  local result = table.concat(vim.api.nvim_buf_get_lines(bufnr, 0, -1, false), "\n") .. "\n"
  assert(result == read(formatted), "the formatted buffer differs from `missionc fmt`:\n" .. result)

  -- shutdown, then exit: the server ends with status 0.
  vim.lsp.stop_client(id)
  assert(vim.wait(TIMEOUT_MS, function()
    return exit_code ~= nil
  end, 20), "the server did not exit after shutdown and exit")
  assert(exit_code == 0, "the server exited with status " .. tostring(exit_code))
  return ("%s: %s at %d:%d, hover `2 min` = 120 s (SI), %d formatting edit(s) applied, server exit 0"):format(
    vim.fn.fnamemodify(mission, ":t"), code, line, col, #edits)
end

local ok, message = pcall(check)
if ok then
  io.stdout:write(message .. "\n")
  vim.cmd("qall!")
else
  io.stderr:write("check.lua: " .. tostring(message) .. "\n")
  vim.cmd("cquit 1")
end
