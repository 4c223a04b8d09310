" The .mission files of missionc.
autocmd BufNewFile,BufRead *.mission setfiletype mission
